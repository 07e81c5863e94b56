//! Writing what a finished trace has after its data: [`tail`].

use super::*;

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
