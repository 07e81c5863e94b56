//! `sdpd`: see `sdpd --help` and docs/cli.md.

fn main() {
    std::process::exit(sdpd_cli::cli::main());
}
