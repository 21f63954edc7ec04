//! The XDMF (version 3) description of a snapshot series: one temporal collection holding one
//! uniform grid per snapshot, with a polyvertex topology (one vertex per particle), the positions
//! as XYZ geometry and every other per-particle dataset as a node attribute. The heavy data stay in
//! the HDF5 files; the XDMF refers to them by relative path (`snap_00000.h5:/density`), so the run
//! directory can be moved as a whole. The topology lists its vertices (`/connectivity`, `0..N-1`),
//! which ParaView's Xdmf3 readers need to make cells. The deviatoric stress is a six-component
//! `Matrix` attribute in the dataset's order `xx yy zz xy xz yz` (ParaView's components 0-5).
//!
//! A snapshot written in pieces (one per rank) is a spatial collection of one uniform grid per
//! piece inside the temporal collection, each piece with its own vertex list.
//!
//! Checked with ParaView 5.11 (one file per snapshot): its "XDMF Reader" and both "Xdmf3 Reader" variants read every
//! attribute of every time step.

use crate::snapshot::{Entry, FieldInfo, Kind, CONNECTIVITY};
use std::fmt::Write;

fn number_type(f: &FieldInfo) -> (&'static str, u32) {
    match f.kind {
        Kind::F64 => ("Float", 8),
        Kind::U32 => ("UInt", 4),
    }
}

fn data_item(out: &mut String, indent: &str, (file, n): (&str, usize), f: &FieldInfo) {
    let (nt, prec) = number_type(f);
    let dims = if f.components() == 1 { format!("{n}") } else { format!("{n} {}", f.components()) };
    let _ = writeln!(
        out,
        r#"{indent}<DataItem Dimensions="{dims}" NumberType="{nt}" Precision="{prec}" Format="HDF">{}:/{}</DataItem>"#,
        xml_escape(file),
        f.name
    );
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The XDMF document for the snapshots written so far (a valid, empty collection when none).
pub(crate) fn document(entries: &[Entry]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    out.push_str("<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
    out.push_str("<Xdmf Version=\"3.0\">\n  <Domain>\n");
    out.push_str("    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for e in entries {
        if let [one] = e.files.as_slice() {
            grid(&mut out, "      ", e, (&one.0, one.1), true);
            continue;
        }
        let name = e.files[0].0.split("_r").next().unwrap_or_default();
        let _ =
            writeln!(out, r#"      <Grid Name="{}" GridType="Collection" CollectionType="Spatial">"#, xml_escape(name));
        let _ = writeln!(out, r#"        <Time Value="{:e}"/>"#, e.time);
        let _ = writeln!(out, r#"        <Information Name="step" Value="{}"/>"#, e.step);
        for (file, n) in &e.files {
            grid(&mut out, "        ", e, (file, *n), false);
        }
        out.push_str("      </Grid>\n");
    }
    out.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    out
}

/// One uniform grid: the particles of one file (with the snapshot's time when `timed`, i.e.
/// when it is not a piece of a spatial collection that carries the time).
fn grid(out: &mut String, indent: &str, e: &Entry, (file, n): (&str, usize), timed: bool) {
    let name = file.trim_end_matches(".h5");
    let _ = writeln!(out, r#"{indent}<Grid Name="{}" GridType="Uniform">"#, xml_escape(name));
    if timed {
        let _ = writeln!(out, r#"{indent}  <Time Value="{:e}"/>"#, e.time);
        let _ = writeln!(out, r#"{indent}  <Information Name="step" Value="{}"/>"#, e.step);
    }
    let _ =
        writeln!(out, r#"{indent}  <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">"#);
    let _ = writeln!(
        out,
        r#"{indent}    <DataItem Dimensions="{n}" NumberType="UInt" Precision="4" Format="HDF">{}:/{CONNECTIVITY}</DataItem>"#,
        xml_escape(file)
    );
    let _ = writeln!(out, "{indent}  </Topology>");
    let inner = format!("{indent}    ");
    for f in e.fields.iter().filter(|f| f.name == "position") {
        let _ = writeln!(out, "{indent}  <Geometry GeometryType=\"XYZ\">");
        data_item(out, &inner, (file, n), f);
        let _ = writeln!(out, "{indent}  </Geometry>");
    }
    for f in e.fields.iter().filter(|f| f.name != "position") {
        let ty = match f.components() {
            1 => "Scalar",
            3 => "Vector",
            _ => "Matrix",
        };
        let _ = writeln!(out, r#"{indent}  <Attribute Name="{}" AttributeType="{ty}" Center="Node">"#, f.name);
        data_item(out, &inner, (file, n), f);
        let _ = writeln!(out, "{indent}  </Attribute>");
    }
    let _ = writeln!(out, "{indent}</Grid>");
}
