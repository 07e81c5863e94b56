//! Scanning and sealing cut, damaged and finished traces.

use super::*;
use mcap::{WriteOptions, records::MessageHeader};
use std::io::Cursor;

/// A writer of trace-like MCAP into `sink` (zstd chunks of `chunk` bytes) with
/// an `/observables` channel and the `sdpd` metadata of time step `dt`; returns
/// the writer and the channel.
fn writer<W: std::io::Write + std::io::Seek>(
    sink: W,
    chunk: u64,
    dt: &str,
) -> (mcap::Writer<W>, u16) {
    let mut w = WriteOptions::new()
        .chunk_size(Some(chunk))
        .compression(Some(mcap::Compression::Zstd))
        .create(sink)
        .unwrap();
    let sid = w.add_schema("s", "jsonschema", b"{}").unwrap();
    let ch = w
        .add_channel(sid, "/observables", "json", &BTreeMap::new())
        .unwrap();
    let mut m = BTreeMap::new();
    m.insert("dt".to_string(), dt.to_string());
    m.insert("log_time_per_time_unit".to_string(), "1e9".to_string());
    w.write_metadata(&mcap::records::Metadata {
        name: "sdpd".into(),
        metadata: m,
    })
    .unwrap();
    (w, ch)
}

/// A trace-like MCAP of `n` observations, chunked small and flushed as asked.
fn sample(n: u64, chunk: u64) -> Vec<u8> {
    let (mut w, ch) = writer(Cursor::new(Vec::new()), chunk, "0.5");
    for k in 0..n {
        let data = format!("{{\"step\":{k},\"pad\":\"{}\"}}", "x".repeat(200));
        let h = MessageHeader {
            channel_id: ch,
            sequence: k as u32,
            log_time: k * 500_000_000,
            publish_time: k * 500_000_000,
        };
        w.write_to_known_channel(&h, data.as_bytes()).unwrap();
    }
    let mut end = BTreeMap::new();
    end.insert("status".to_string(), "completed".to_string());
    end.insert("last_step".to_string(), (n - 1).to_string());
    w.write_metadata(&mcap::records::Metadata {
        name: "sdpd.end".into(),
        metadata: end,
    })
    .unwrap();
    w.finish().unwrap();
    w.into_inner().into_inner()
}

fn read_back(buf: &[u8]) -> (u64, BTreeMap<String, BTreeMap<String, String>>) {
    let summary = mcap::Summary::read(buf).unwrap().expect("a summary");
    let mut n = 0;
    for m in mcap::MessageStream::new(buf).unwrap() {
        m.unwrap();
        n += 1;
    }
    assert!(n == 0 || !summary.chunk_indexes.is_empty());
    assert_eq!(summary.stats.as_ref().unwrap().message_count, n);
    // Every chunk through its index.
    let mut indexed = 0;
    for ci in &summary.chunk_indexes {
        indexed += summary.stream_chunk(buf, ci).unwrap().count() as u64;
    }
    assert_eq!(indexed, n);
    // Each chunk's message indexes (where it has them) list its messages.
    for ci in summary
        .chunk_indexes
        .iter()
        .filter(|c| !c.message_index_offsets.is_empty())
    {
        let idx = summary.read_message_indexes(buf, ci).unwrap();
        let listed = idx.values().map(|v| v.len()).sum::<usize>();
        assert_eq!(listed, summary.stream_chunk(buf, ci).unwrap().count());
    }
    let mut meta = BTreeMap::new();
    for mi in &summary.metadata_indexes {
        let m = mcap::read::metadata(buf, mi).unwrap();
        meta.insert(m.name, m.metadata);
    }
    (n, meta)
}

#[test]
fn a_finished_file_scans_whole() {
    let buf = sample(300, 4096);
    let s = scan(&buf);
    assert!(s.problem.is_none() && s.data_end && s.end_magic, "{s:?}");
    assert_eq!(s.messages(), 300);
    assert_eq!(s.last_step, Some(299));
    assert_eq!(s.end().unwrap().map["status"], "completed");
}

#[test]
fn a_file_cut_anywhere_seals_to_a_valid_trace_of_every_whole_chunk() {
    let buf = sample(300, 4096);
    let whole = scan(&buf);
    for cut in (9..buf.len()).step_by(997) {
        let part = &buf[..cut];
        let s = scan(part);
        assert!(s.cut as usize <= cut);
        let kept: u64 = whole
            .chunks
            .iter()
            .filter(|c| c.offset + c.length <= s.cut)
            .count() as u64;
        assert_eq!(kept as usize, s.chunks.len(), "cut {cut}");
        let mut end = BTreeMap::new();
        end.insert("status".to_string(), "recovered".to_string());
        let out = sealed(part, &s, &end);
        let (n, meta) = read_back(&out);
        assert_eq!(n, s.messages());
        assert_eq!(meta["sdpd.end"]["status"], "recovered");
        if s.chunks.len() > 1 {
            assert!(meta.contains_key("sdpd"));
        }
        // The sealed file scans clean.
        let again = scan(&out);
        assert!(
            again.problem.is_none() && again.data_end,
            "cut {cut}: {again:?}"
        );
    }
}

#[test]
fn a_damaged_chunk_is_found_and_the_file_before_it_kept() {
    let mut buf = sample(300, 4096);
    let s0 = scan(&buf);
    let c = &s0.chunks[s0.chunks.len() / 2];
    let mid = (c.offset + c.length / 2) as usize;
    buf[mid] ^= 0xff;
    let s = scan(&buf);
    let p = s.problem.clone().expect("a problem");
    assert!(p.contains("chunk at byte"), "{p}");
    assert!(!s.cut_short);
    assert_eq!(s.cut, c.offset);
    let out = sealed(&buf, &s, &BTreeMap::new());
    let (n, _) = read_back(&out);
    assert_eq!(n, s.messages());
    assert!(n < 300);
}

/// A file that fills up after `room` bytes, as a full disk does.
struct FullAfter {
    inner: Cursor<Vec<u8>>,
    room: u64,
}

impl std::io::Write for FullAfter {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        let pos = self.inner.position();
        if pos >= self.room {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        let n = b.len().min((self.room - pos) as usize);
        std::io::Write::write(&mut self.inner, &b[..n])
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FullAfter {
    fn seek(&mut self, to: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(to)
    }
}

#[test]
fn a_writer_that_runs_out_of_room_names_the_cause_and_seals_to_what_fit() {
    for room in [3_000u64, 20_000, 50_000, 90_000] {
        let sink = FullAfter {
            inner: Cursor::new(Vec::new()),
            room,
        };
        let (mut w, ch) = writer(std::io::BufWriter::new(sink), 4096, "1");
        let mut failed = None;
        for k in 0..10_000u64 {
            let data = format!("{{\"step\":{k},\"x\":{}}}", k * 7919 % 1000);
            let h = MessageHeader {
                channel_id: ch,
                sequence: k as u32,
                log_time: k * 1_000_000_000,
                publish_time: k * 1_000_000_000,
            };
            if let Err(e) = w.write_to_known_channel(&h, data.as_bytes()) {
                failed = Some((k, crate::error::cause(&e)));
                break;
            }
        }
        let (k, cause) = failed.expect("the sink fills up");
        assert!(cause.contains("No space left on device"), "{cause}");
        // What reached the file (not what the buffer still held).
        let buf = w.into_inner().into_parts().0.inner.into_inner();
        assert!(buf.len() as u64 <= room);
        let s = scan(&buf);
        assert!(s.cut_short || s.problem.is_none(), "room {room}: {s:?}");
        let mut end = BTreeMap::new();
        end.insert("status".to_string(), "failed".to_string());
        let out = sealed(&buf, &s, &end);
        let (n, meta) = read_back(&out);
        assert_eq!(meta["sdpd.end"]["status"], "failed");
        // Every message of every whole chunk, in order: steps 0 to n - 1.
        assert!(n <= k);
        assert_eq!(s.last_step.map_or(0, |x| x + 1), n, "room {room}");
        if room >= 20_000 {
            assert!(n > 0, "room {room}");
        }
    }
}

#[test]
fn an_existing_end_record_is_replaced() {
    let buf = sample(50, 4096);
    let s = scan(&buf);
    let mut end = BTreeMap::new();
    end.insert("status".to_string(), "failed".to_string());
    let out = sealed(&buf, &s, &end);
    let (_, meta) = read_back(&out);
    assert_eq!(meta["sdpd.end"]["status"], "failed");
    assert_eq!(scan(&out).metadata.len(), 2);
}
