//! The XDMF (version 3) description of a snapshot series: one temporal collection holding one
//! uniform grid per snapshot, with a polyvertex topology (one vertex per particle), the positions
//! as XYZ geometry and every other per-particle dataset as a node attribute. The heavy data stay in
//! the HDF5 files; the XDMF refers to them by relative path (`snap_00000.h5:/density`), so the run
//! directory can be moved as a whole. The topology lists its vertices (`/connectivity`, `0..N-1`),
//! which ParaView's Xdmf3 readers need to make cells. The deviatoric stress is a six-component
//! `Matrix` attribute in the dataset's order `xx yy zz xy xz yz` (ParaView's components 0-5).
//!
//! Checked with ParaView 5.11: its "XDMF Reader" and both "Xdmf3 Reader" variants read every
//! attribute of every time step.

use crate::snapshot::{Entry, FieldInfo, Kind, CONNECTIVITY};
use std::fmt::Write;

fn number_type(f: &FieldInfo) -> (&'static str, u32) {
    match f.kind {
        Kind::F64 => ("Float", 8),
        Kind::U32 => ("UInt", 4),
    }
}

fn data_item(out: &mut String, indent: &str, e: &Entry, f: &FieldInfo) {
    let (nt, prec) = number_type(f);
    let dims = if f.components() == 1 { format!("{}", e.n) } else { format!("{} {}", e.n, f.components()) };
    let _ = writeln!(
        out,
        r#"{indent}<DataItem Dimensions="{dims}" NumberType="{nt}" Precision="{prec}" Format="HDF">{}:/{}</DataItem>"#,
        xml_escape(&e.file),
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
        let name = e.file.trim_end_matches(".h5");
        let _ = writeln!(out, r#"      <Grid Name="{}" GridType="Uniform">"#, xml_escape(name));
        let _ = writeln!(out, r#"        <Time Value="{:e}"/>"#, e.time);
        let _ = writeln!(out, r#"        <Information Name="step" Value="{}"/>"#, e.step);
        let _ = writeln!(
            out,
            r#"        <Topology TopologyType="Polyvertex" NumberOfElements="{}" NodesPerElement="1">"#,
            e.n
        );
        let _ = writeln!(
            out,
            r#"          <DataItem Dimensions="{}" NumberType="UInt" Precision="4" Format="HDF">{}:/{CONNECTIVITY}</DataItem>"#,
            e.n,
            xml_escape(&e.file)
        );
        out.push_str("        </Topology>\n");
        for f in &e.fields {
            if f.name == "position" {
                out.push_str("        <Geometry GeometryType=\"XYZ\">\n");
                data_item(&mut out, "          ", e, f);
                out.push_str("        </Geometry>\n");
            }
        }
        for f in e.fields.iter().filter(|f| f.name != "position") {
            let ty = match f.components() {
                1 => "Scalar",
                3 => "Vector",
                _ => "Matrix",
            };
            let _ = writeln!(out, r#"        <Attribute Name="{}" AttributeType="{ty}" Center="Node">"#, f.name);
            data_item(&mut out, "          ", e, f);
            out.push_str("        </Attribute>\n");
        }
        out.push_str("      </Grid>\n");
    }
    out.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    out
}
