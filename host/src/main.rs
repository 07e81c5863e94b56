fn main() {
    println!("sdpd {}", sdpd::VERSION);
}
