//! What a checkpoint file says before its rows: the leading fields of a [`Checkpoint`] and of a
//! [`CheckpointPart`], read from the start of the file alone (a few kilobytes, the scenario's
//! text), so that a resumed run chooses the newest complete checkpoint and the parts each rank
//! needs without reading every part's rows.
//!
//! bincode encodes a struct as its fields in order, so a struct of a checkpoint's first fields
//! decodes from the start of its encoding; the tests below check it against the whole decode.

use super::{Checkpoint, CheckpointPart, CHECKPOINT_FORMAT};
use crate::error::ConfigError;
use crate::math::Real;
use bincode::Options;
use serde::Deserialize;
use std::ops::Range;

/// The leading fields of a [`Checkpoint`], in its order.
#[derive(Clone, Debug, Deserialize)]
pub struct CheckpointHeader {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// Code version that wrote it.
    pub code_version: String,
    /// The scenario text.
    pub scenario_source: String,
    /// The scenario's file name.
    pub scenario_file: String,
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub step: u64,
}

/// The leading fields of a [`CheckpointPart`], in its order.
#[derive(Clone, Debug, Deserialize)]
pub struct PartHeader {
    /// [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// This part's rank.
    pub piece: usize,
    /// Number of parts.
    pub pieces: usize,
    /// The real rows (global ids) the part holds.
    pub rows: Range<usize>,
    /// Real particles of the whole checkpoint.
    pub n_real: usize,
    /// The header of the part's checkpoint.
    pub ck: CheckpointHeader,
}

/// Largest header read (bytes): a scenario's text is far shorter; a damaged file's lengths are
/// refused instead of allocated.
const HEADER_LIMIT: u64 = 1 << 26;

/// Decode a `T` from the start of `r` with the encoding of `bincode::serialize` (fixed-width
/// integers, trailing bytes allowed: the rows that follow).
fn read_prefix<T: serde::de::DeserializeOwned>(r: &mut dyn std::io::Read) -> bincode::Result<T> {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .allow_trailing_bytes()
        .with_limit(HEADER_LIMIT)
        .deserialize_from(r)
}

fn refuse(origin: &str, message: String) -> ConfigError {
    ConfigError { file: origin.to_string(), line: None, key: None, message }
}

fn check_format(format: u32, origin: &str) -> Result<(), ConfigError> {
    if format != CHECKPOINT_FORMAT {
        return Err(refuse(origin, format!("checkpoint format {format} is not the supported {CHECKPOINT_FORMAT}")));
    }
    Ok(())
}

impl Checkpoint {
    /// The header of the checkpoint at the start of `r`, refusing other formats. `origin` names
    /// the file in the error.
    pub fn read_header(r: &mut dyn std::io::Read, origin: &str) -> Result<CheckpointHeader, ConfigError> {
        let h: CheckpointHeader =
            read_prefix(r).map_err(|e| refuse(origin, format!("not a readable sph checkpoint: {e}")))?;
        check_format(h.format, origin)?;
        Ok(h)
    }
}

impl CheckpointPart {
    /// The header of the checkpoint part at the start of `r`, refusing other formats. `origin`
    /// names the file in the error.
    pub fn read_header(r: &mut dyn std::io::Read, origin: &str) -> Result<PartHeader, ConfigError> {
        let h: PartHeader =
            read_prefix(r).map_err(|e| refuse(origin, format!("not a readable sph checkpoint part: {e}")))?;
        check_format(h.format, origin)?;
        check_format(h.ck.format, origin)?;
        Ok(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::parse_scenario;
    use crate::solver::Solver;

    /// The headers read from the start of a checkpoint's and a part's bytes are the fields the
    /// whole decode gives, read from the header's bytes alone (one byte fewer is refused); a
    /// damaged start is refused, naming the file.
    #[test]
    fn a_header_is_read_from_the_start_of_its_checkpoint_alone() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml");
        let mut sc = parse_scenario(&std::fs::read_to_string(path).expect("scenario"), path).expect("scenario");
        sc.max_steps = Some(3);
        let mut s = Solver::new(sc);
        s.run(|_| true).expect("three steps");
        let ck = s.checkpoint();
        let bytes = ck.to_bytes();
        let h = Checkpoint::read_header(&mut &bytes[..], "checkpoint.bin").expect("header");
        assert_eq!((h.step, h.time, h.format), (ck.step, ck.time, ck.format));
        assert_eq!((&h.scenario_source, &h.scenario_file), (&ck.scenario_source, &ck.scenario_file));
        // format, three strings (a length and the bytes each), time, step.
        let strings = h.code_version.len() + h.scenario_source.len() + h.scenario_file.len();
        let ck_header = 4 + 3 * 8 + strings + 8 + 8;
        let n = s.particles.n_real;
        let part = ck.part(&[0, n / 3, n], 1).to_bytes();
        // format, piece, pieces, rows (two bounds), n_real, then the checkpoint's header.
        let part_header = 4 + 8 + 8 + 16 + 8 + ck_header;
        let ph = CheckpointPart::read_header(&mut &part[..part_header], "checkpoint_r0001.bin").expect("header");
        assert!(CheckpointPart::read_header(&mut &part[..part_header - 1], "p").is_err(), "read past the header");
        let whole = CheckpointPart::from_bytes(&part, "checkpoint_r0001.bin").expect("part");
        assert_eq!((ph.piece, ph.pieces, ph.rows.clone(), ph.n_real), (1, 2, n / 3..n, n));
        assert_eq!((ph.ck.step, whole.step(), whole.rows), (3, 3, ph.rows));
        let mut damaged = part.clone();
        damaged[0] ^= 0xff;
        let e = CheckpointPart::read_header(&mut &damaged[..], "out/bar/checkpoint_r0001.bin").expect_err("damaged");
        assert!(e.to_string().contains("out/bar/checkpoint_r0001.bin") && e.to_string().contains("format"), "{e}");
    }
}
