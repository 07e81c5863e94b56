//! Checking and mending traces at the level of MCAP records: [`scan`] walks a
//! trace record by record (every chunk decompressed and its CRC checked) and
//! finds the end of the last intact record; [`tail`] writes what a finished
//! trace has after its data (an end record, the data end, the summary with every
//! schema, channel, statistic, metadata and chunk index, the summary offsets, the
//! footer and the magic), so that the intact part of a killed, cut or damaged
//! trace followed by [`tail`] is a valid, indexed MCAP file. `sdpd recover` and a
//! run whose disk fills up use it; `inspect` and `analyze` use [`scan`] to refuse
//! a damaged trace.

use mcap::records::Record;
use std::collections::BTreeMap;

const OP_FOOTER: u8 = 0x02;
const OP_SCHEMA: u8 = 0x03;
const OP_CHANNEL: u8 = 0x04;
const OP_MESSAGE: u8 = 0x05;
const OP_CHUNK: u8 = 0x06;
const OP_MESSAGE_INDEX: u8 = 0x07;
const OP_CHUNK_INDEX: u8 = 0x08;
const OP_STATISTICS: u8 = 0x0B;
const OP_METADATA: u8 = 0x0C;
const OP_METADATA_INDEX: u8 = 0x0D;
const OP_SUMMARY_OFFSET: u8 = 0x0E;
const OP_DATA_END: u8 = 0x0F;

/// A schema record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SchemaRec {
    /// Name.
    pub name: String,
    /// Encoding.
    pub encoding: String,
    /// Data.
    pub data: Vec<u8>,
}

/// A channel record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChannelRec {
    /// Schema id.
    pub schema_id: u16,
    /// Topic.
    pub topic: String,
    /// Message encoding.
    pub encoding: String,
    /// Metadata.
    pub metadata: BTreeMap<String, String>,
}

/// Where a chunk is and what it holds, for its chunk index.
#[derive(Clone, Debug)]
pub struct ChunkAt {
    /// Offset of the chunk record.
    pub offset: u64,
    /// Bytes of the chunk record (opcode and length included).
    pub length: u64,
    /// Earliest and latest log time.
    pub times: (u64, u64),
    /// Offset of each channel's message index record.
    pub index_offsets: BTreeMap<u16, u64>,
    /// Bytes of the message index records after the chunk.
    pub index_length: u64,
    /// Compression.
    pub compression: String,
    /// Compressed and uncompressed sizes.
    pub sizes: (u64, u64),
    /// The channels of its messages (each has a message index after the chunk).
    pub channels: Vec<u16>,
}

/// A metadata record.
#[derive(Clone, Debug)]
pub struct MetaAt {
    /// Offset of the record.
    pub offset: u64,
    /// Bytes of the record.
    pub length: u64,
    /// Name.
    pub name: String,
    /// Keys and values.
    pub map: BTreeMap<String, String>,
}

/// What [`scan`] found.
#[derive(Clone, Debug, Default)]
pub struct Scan {
    /// File length.
    pub len: u64,
    /// End of the last intact record of the data section.
    pub cut: u64,
    /// Schemas by id.
    pub schemas: BTreeMap<u16, SchemaRec>,
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelRec>,
    /// Chunks before the cut.
    pub chunks: Vec<ChunkAt>,
    /// Metadata records before the cut.
    pub metadata: Vec<MetaAt>,
    /// Messages per channel before the cut.
    pub counts: BTreeMap<u16, u64>,
    /// Earliest and latest log time before the cut.
    pub times: Option<(u64, u64)>,
    /// The largest `step` of an `/observables` or `/profiles` message.
    pub last_step: Option<u64>,
    /// The largest log time of a `/particles` or `/chains` frame.
    pub last_frame_time: Option<u64>,
    /// What stopped the scan before the data end: a damaged record, or the file
    /// ending inside one.
    pub problem: Option<String>,
    /// Whether the problem is the file ending inside a record (a cut, as a
    /// killed run leaves) rather than a damaged record that the file goes on after.
    pub cut_short: bool,
    /// Whether the data end record was reached (a finished trace).
    pub data_end: bool,
    /// Whether the file ends with the MCAP magic (it was finished once).
    pub end_magic: bool,
}

impl Scan {
    /// The `sdpd.end` record, if the data holds one.
    pub fn end(&self) -> Option<&MetaAt> {
        self.metadata.iter().rev().find(|m| m.name == "sdpd.end")
    }

    /// The `sdpd` record, if the data holds one.
    pub fn meta(&self) -> Option<&MetaAt> {
        self.metadata.iter().find(|m| m.name == "sdpd")
    }

    /// The last step the data holds: the last observation, or the last frame
    /// (from its log time and the metadata's `log_time_per_time_unit` and `dt`).
    pub fn step_reached(&self) -> Option<u64> {
        let from_frames = self.last_frame_time.and_then(|t| {
            let m = &self.meta()?.map;
            let ticks: f64 = m.get("log_time_per_time_unit")?.parse().ok()?;
            let dt: f64 = m.get("dt")?.parse().ok()?;
            let per = ticks * dt;
            (per > 0.0).then(|| (t as f64 / per).round() as u64)
        });
        match (self.last_step, from_frames) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        }
    }

    /// Messages before the cut.
    pub fn messages(&self) -> u64 {
        self.counts.values().sum()
    }
}

fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

fn span(r: &mut Option<(u64, u64)>, a: u64, b: u64) {
    *r = Some(match *r {
        None => (a, b),
        Some((x, y)) => (x.min(a), y.max(b)),
    });
}

/// What one chunk holds, gathered before it is accepted.
#[derive(Default)]
struct ChunkContent {
    schemas: Vec<(u16, SchemaRec)>,
    channels: Vec<(u16, ChannelRec)>,
    counts: BTreeMap<u16, u64>,
    steps: Option<u64>,
    frame_time: Option<u64>,
}

fn step_of(data: &[u8]) -> Option<u64> {
    #[derive(serde::Deserialize)]
    struct Step {
        step: u64,
    }
    serde_json::from_slice::<Step>(data).ok().map(|s| s.step)
}

fn read_chunk(
    header: mcap::records::ChunkHeader,
    data: &[u8],
    channels: &BTreeMap<u16, ChannelRec>,
) -> Result<ChunkContent, String> {
    let mut c = ChunkContent::default();
    let reader = mcap::read::ChunkReader::new(header, data).map_err(|e| e.to_string())?;
    for rec in reader {
        match rec.map_err(|e| e.to_string())? {
            Record::Schema { header, data } => c.schemas.push((
                header.id,
                SchemaRec {
                    name: header.name,
                    encoding: header.encoding,
                    data: data.into_owned(),
                },
            )),
            Record::Channel(ch) => c.channels.push((
                ch.id,
                ChannelRec {
                    schema_id: ch.schema_id,
                    topic: ch.topic,
                    encoding: ch.message_encoding,
                    metadata: ch.metadata,
                },
            )),
            Record::Message { header, data } => {
                *c.counts.entry(header.channel_id).or_default() += 1;
                let topic = channels
                    .get(&header.channel_id)
                    .or_else(|| {
                        c.channels
                            .iter()
                            .find(|x| x.0 == header.channel_id)
                            .map(|x| &x.1)
                    })
                    .map_or("", |ch| ch.topic.as_str());
                match topic {
                    "/observables" | "/profiles" => {
                        if let Some(s) = step_of(&data) {
                            c.steps = Some(c.steps.map_or(s, |x| x.max(s)));
                        }
                    }
                    "/particles" | "/chains" => {
                        let t = header.log_time;
                        c.frame_time = Some(c.frame_time.map_or(t, |x| x.max(t)));
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    Ok(c)
}

/// Walk the records of a trace from the start, checking each (chunks are
/// decompressed and their CRCs checked), up to the data end or the first record
/// that is damaged or cut off.
pub fn scan(buf: &[u8]) -> Scan {
    let len = buf.len();
    let mut s = Scan {
        len: len as u64,
        end_magic: len >= 16 && buf.ends_with(mcap::MAGIC),
        ..Scan::default()
    };
    if len < 8 || &buf[..8] != mcap::MAGIC {
        s.problem = Some("not an MCAP file (wrong magic)".into());
        return s;
    }
    let mut at = 8usize;
    s.cut = 8;
    while at < len {
        let Some(op) = buf.get(at).copied() else {
            break;
        };
        let Some(rlen) = u64_at(buf, at + 1) else {
            s.problem = Some(format!("the file ends inside a record at byte {at}"));
            s.cut_short = true;
            break;
        };
        let end = (at as u64 + 9)
            .checked_add(rlen)
            .filter(|&e| e <= len as u64);
        let Some(end) = end.map(|e| e as usize) else {
            s.problem = Some(format!(
                "the file ends inside a record at byte {at} (opcode 0x{op:02x}, {rlen} bytes announced, {} left)",
                len - at - 9
            ));
            s.cut_short = true;
            break;
        };
        let body = &buf[at + 9..end];
        let bad = |what: &str, e: String| format!("{what} at byte {at}: {e}");
        match op {
            OP_DATA_END => {
                s.data_end = true;
                break;
            }
            OP_FOOTER | OP_CHUNK_INDEX | OP_STATISTICS | OP_METADATA_INDEX | OP_SUMMARY_OFFSET => {
                // The summary without a data end: treat the data as ending here.
                break;
            }
            OP_CHUNK => {
                let parsed = mcap::parse_record(op, body);
                let Ok(Record::Chunk { header, data }) = parsed else {
                    s.problem = Some(bad("chunk", "its header does not parse".into()));
                    break;
                };
                let info = (
                    header.message_start_time,
                    header.message_end_time,
                    header.compression.clone(),
                    header.compressed_size,
                    header.uncompressed_size,
                );
                match read_chunk(header, &data, &s.channels) {
                    Ok(c) => {
                        for (id, r) in c.schemas {
                            s.schemas.insert(id, r);
                        }
                        for (id, r) in c.channels {
                            s.channels.insert(id, r);
                        }
                        let n: u64 = c.counts.values().sum();
                        let channels: Vec<u16> = c.counts.keys().copied().collect();
                        for (id, k) in c.counts {
                            *s.counts.entry(id).or_default() += k;
                        }
                        if n > 0 {
                            span(&mut s.times, info.0, info.1);
                        }
                        if let Some(st) = c.steps {
                            s.last_step = Some(s.last_step.map_or(st, |x| x.max(st)));
                        }
                        if let Some(t) = c.frame_time {
                            s.last_frame_time = Some(s.last_frame_time.map_or(t, |x| x.max(t)));
                        }
                        s.chunks.push(ChunkAt {
                            offset: at as u64,
                            length: (end - at) as u64,
                            times: (info.0, info.1),
                            index_offsets: BTreeMap::new(),
                            index_length: 0,
                            compression: info.2,
                            sizes: (info.3, info.4),
                            channels,
                        });
                    }
                    Err(e) => {
                        s.problem = Some(bad("chunk", e));
                        break;
                    }
                }
            }
            OP_MESSAGE_INDEX => match mcap::parse_record(op, body) {
                Ok(Record::MessageIndex(mi)) => {
                    if let Some(c) = s.chunks.last_mut() {
                        c.index_offsets.insert(mi.channel_id, at as u64);
                        c.index_length += (end - at) as u64;
                    }
                }
                _ => {
                    s.problem = Some(bad("message index", "does not parse".into()));
                    break;
                }
            },
            OP_METADATA => match mcap::parse_record(op, body) {
                Ok(Record::Metadata(m)) => s.metadata.push(MetaAt {
                    offset: at as u64,
                    length: (end - at) as u64,
                    name: m.name,
                    map: m.metadata,
                }),
                _ => {
                    s.problem = Some(bad("metadata record", "does not parse".into()));
                    break;
                }
            },
            OP_SCHEMA | OP_CHANNEL | OP_MESSAGE => {
                // sdpd writes these inside chunks; accept them outside too.
                match mcap::parse_record(op, body) {
                    Ok(Record::Schema { header, data }) => {
                        s.schemas.insert(
                            header.id,
                            SchemaRec {
                                name: header.name,
                                encoding: header.encoding,
                                data: data.into_owned(),
                            },
                        );
                    }
                    Ok(Record::Channel(ch)) => {
                        s.channels.insert(
                            ch.id,
                            ChannelRec {
                                schema_id: ch.schema_id,
                                topic: ch.topic,
                                encoding: ch.message_encoding,
                                metadata: ch.metadata,
                            },
                        );
                    }
                    Ok(Record::Message { header, .. }) => {
                        *s.counts.entry(header.channel_id).or_default() += 1;
                        span(&mut s.times, header.log_time, header.log_time);
                    }
                    _ => {
                        s.problem = Some(bad("record", "does not parse".into()));
                        break;
                    }
                }
            }
            _ => {}
        }
        at = end;
        s.cut = end as u64;
    }
    // A cut among the message indexes after the last chunk: keep the chunk
    // without an index (readers then read it whole) and drop the partial ones.
    if let Some(c) = s.chunks.last_mut()
        && c.index_offsets.len() != c.channels.len()
    {
        c.index_offsets.clear();
        c.index_length = 0;
        s.cut = s.cut.min(c.offset + c.length);
    }
    s
}

// ---------------------------------------------------------------- writing

fn rec(out: &mut Vec<u8>, op: u8, body: &[u8]) {
    out.push(op);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
}

fn put_str(b: &mut Vec<u8>, s: &str) {
    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
    b.extend_from_slice(s.as_bytes());
}

fn put_map(b: &mut Vec<u8>, m: &BTreeMap<String, String>) {
    let mut inner = Vec::new();
    for (k, v) in m {
        put_str(&mut inner, k);
        put_str(&mut inner, v);
    }
    b.extend_from_slice(&(inner.len() as u32).to_le_bytes());
    b.extend_from_slice(&inner);
}

fn put_map_u16_u64(b: &mut Vec<u8>, m: &BTreeMap<u16, u64>) {
    b.extend_from_slice(&((m.len() * 10) as u32).to_le_bytes());
    for (k, v) in m {
        b.extend_from_slice(&k.to_le_bytes());
        b.extend_from_slice(&v.to_le_bytes());
    }
}

/// The metadata record `name` with `map`.
pub fn metadata_record(name: &str, map: &BTreeMap<String, String>) -> Vec<u8> {
    let mut body = Vec::new();
    put_str(&mut body, name);
    put_map(&mut body, map);
    let mut out = Vec::new();
    rec(&mut out, OP_METADATA, &body);
    out
}

/// What follows the intact data of `s` (which ends at `s.cut`, where the result
/// is to be written) to make a finished trace: the `end` metadata record (in place
/// of any `sdpd.end` record the data holds: then write the result at that record's
/// offset, [`seal_at`]), the data end, the summary and the footer.
pub fn tail(s: &Scan, end: &BTreeMap<String, String>) -> (u64, Vec<u8>) {
    let at = seal_at(s);
    let mut metadata: Vec<MetaAt> = s
        .metadata
        .iter()
        .filter(|m| m.offset < at)
        .cloned()
        .collect();
    let mut out = Vec::new();
    let end_rec = metadata_record("sdpd.end", end);
    metadata.push(MetaAt {
        offset: at,
        length: end_rec.len() as u64,
        name: "sdpd.end".into(),
        map: end.clone(),
    });
    out.extend_from_slice(&end_rec);
    rec(&mut out, OP_DATA_END, &0u32.to_le_bytes());
    let pos = |out: &Vec<u8>| at + out.len() as u64;
    let summary_start = pos(&out);
    let mut groups: Vec<(u8, u64, u64)> = Vec::new();
    // Schemas.
    let g = pos(&out);
    for (id, sc) in &s.schemas {
        let mut b = Vec::new();
        b.extend_from_slice(&id.to_le_bytes());
        put_str(&mut b, &sc.name);
        put_str(&mut b, &sc.encoding);
        b.extend_from_slice(&(sc.data.len() as u32).to_le_bytes());
        b.extend_from_slice(&sc.data);
        rec(&mut out, OP_SCHEMA, &b);
    }
    if !s.schemas.is_empty() {
        groups.push((OP_SCHEMA, g, pos(&out) - g));
    }
    // Channels.
    let g = pos(&out);
    for (id, ch) in &s.channels {
        let mut b = Vec::new();
        b.extend_from_slice(&id.to_le_bytes());
        b.extend_from_slice(&ch.schema_id.to_le_bytes());
        put_str(&mut b, &ch.topic);
        put_str(&mut b, &ch.encoding);
        put_map(&mut b, &ch.metadata);
        rec(&mut out, OP_CHANNEL, &b);
    }
    if !s.channels.is_empty() {
        groups.push((OP_CHANNEL, g, pos(&out) - g));
    }
    // Statistics.
    let g = pos(&out);
    {
        let chunks: Vec<&ChunkAt> = s.chunks.iter().filter(|c| c.offset < at).collect();
        let mut b = Vec::new();
        b.extend_from_slice(&s.messages().to_le_bytes());
        b.extend_from_slice(&(s.schemas.len() as u16).to_le_bytes());
        b.extend_from_slice(&(s.channels.len() as u32).to_le_bytes());
        b.extend_from_slice(&0u32.to_le_bytes());
        b.extend_from_slice(&(metadata.len() as u32).to_le_bytes());
        b.extend_from_slice(&(chunks.len() as u32).to_le_bytes());
        let (t0, t1) = s.times.unwrap_or((0, 0));
        b.extend_from_slice(&t0.to_le_bytes());
        b.extend_from_slice(&t1.to_le_bytes());
        put_map_u16_u64(&mut b, &s.counts);
        rec(&mut out, OP_STATISTICS, &b);
    }
    groups.push((OP_STATISTICS, g, pos(&out) - g));
    // Metadata indexes.
    let g = pos(&out);
    for m in &metadata {
        let mut b = Vec::new();
        b.extend_from_slice(&m.offset.to_le_bytes());
        b.extend_from_slice(&m.length.to_le_bytes());
        put_str(&mut b, &m.name);
        rec(&mut out, OP_METADATA_INDEX, &b);
    }
    groups.push((OP_METADATA_INDEX, g, pos(&out) - g));
    // Chunk indexes.
    let g = pos(&out);
    let mut any = false;
    for c in s.chunks.iter().filter(|c| c.offset < at) {
        any = true;
        let mut b = Vec::new();
        b.extend_from_slice(&c.times.0.to_le_bytes());
        b.extend_from_slice(&c.times.1.to_le_bytes());
        b.extend_from_slice(&c.offset.to_le_bytes());
        b.extend_from_slice(&c.length.to_le_bytes());
        put_map_u16_u64(&mut b, &c.index_offsets);
        b.extend_from_slice(&c.index_length.to_le_bytes());
        put_str(&mut b, &c.compression);
        b.extend_from_slice(&c.sizes.0.to_le_bytes());
        b.extend_from_slice(&c.sizes.1.to_le_bytes());
        rec(&mut out, OP_CHUNK_INDEX, &b);
    }
    if any {
        groups.push((OP_CHUNK_INDEX, g, pos(&out) - g));
    }
    // Summary offsets, footer, magic.
    let offsets_start = pos(&out);
    for (op, start, length) in &groups {
        let mut b = vec![*op];
        b.extend_from_slice(&start.to_le_bytes());
        b.extend_from_slice(&length.to_le_bytes());
        rec(&mut out, OP_SUMMARY_OFFSET, &b);
    }
    let mut b = Vec::new();
    b.extend_from_slice(&summary_start.to_le_bytes());
    b.extend_from_slice(&offsets_start.to_le_bytes());
    b.extend_from_slice(&0u32.to_le_bytes());
    rec(&mut out, OP_FOOTER, &b);
    out.extend_from_slice(mcap::MAGIC);
    (at, out)
}

/// Where [`tail`] goes: the cut, or an `sdpd.end` record before it (which the
/// tail's end record replaces).
pub fn seal_at(s: &Scan) -> u64 {
    s.end().map_or(s.cut, |e| e.offset.min(s.cut))
}

/// Write the intact part of `buf` (scanned as `s`) and its [`tail`] with `end`
/// to `out`: a valid, indexed MCAP file.
pub fn sealed(buf: &[u8], s: &Scan, end: &BTreeMap<String, String>) -> Vec<u8> {
    let (at, t) = tail(s, end);
    let mut out = buf[..at as usize].to_vec();
    out.extend_from_slice(&t);
    out
}

#[cfg(test)]
mod tests {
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
}
