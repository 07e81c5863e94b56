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

mod scan;
mod tail;
#[cfg(test)]
mod tests;

pub use scan::scan;
pub use tail::{metadata_record, seal_at, sealed, tail};
