//! Walking a trace record by record: [`scan`].

use super::*;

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
