//! ParaView-readable VTK XML UnstructuredGrid (.vtu) files and .pvd time collections.
//!
//! Arrays are written `format="binary"`: inline base64 of a little-endian `UInt32`
//! byte count followed by the raw little-endian values, encoded as one stream (the
//! layout VTK's own writer produces). Values are written bit-exact, NaN and
//! infinities included, so a diverged state can still be inspected.

use super::atomic::write_atomic;
use std::fmt::Write as _;
use std::io::{self, Write as _};
use std::path::{Component, Path, PathBuf};

use base64::engine::general_purpose::{GeneralPurpose, STANDARD};
use base64::write::EncoderStringWriter;

/// VTK cell type id of a 4-node quadrilateral.
const VTK_QUAD: u8 = 9;

/// A 2-D mesh of bilinear quadrilaterals; points get z = 0.
#[derive(Debug, Clone, Copy)]
pub struct VtuMesh<'a> {
    pub points: &'a [[f64; 2]],
    /// Q4 cells, node ids counter-clockwise; written as `VTK_QUAD` (type 9).
    pub cells: &'a [[usize; 4]],
}

/// Values of one field, one entry per point or per cell.
#[derive(Debug, Clone, Copy)]
pub enum FieldData<'a> {
    Scalar(&'a [f64]),
    /// Written with 3 components (z = 0) so ParaView treats it as a vector (glyphs, warp).
    Vector2(&'a [[f64; 2]]),
}

impl FieldData<'_> {
    fn len(&self) -> usize {
        match self {
            FieldData::Scalar(v) => v.len(),
            FieldData::Vector2(v) => v.len(),
        }
    }
}

/// A field with the name shown in ParaView.
#[derive(Debug, Clone, Copy)]
pub struct NamedField<'a> {
    pub name: &'a str,
    pub data: FieldData<'a>,
}

/// Writes a .vtu; point_data lengths must equal points.len(), cell_data lengths cells.len(); a mismatch is an io::Error of kind InvalidInput naming the field and both lengths.
///
/// A cell referring to a missing point is also `InvalidInput`. The file is built in
/// memory and written with [`write_atomic`], so readers never see a partial file.
pub fn write_vtu(path: &Path, mesh: &VtuMesh, point_data: &[NamedField], cell_data: &[NamedField]) -> io::Result<()> {
    let (np, nc) = (mesh.points.len(), mesh.cells.len());
    check_lengths("point", point_data, np, "points")?;
    check_lengths("cell", cell_data, nc, "cells")?;
    if let Some((c, &id)) = mesh
        .cells
        .iter()
        .enumerate()
        .find_map(|(c, ids)| ids.iter().find(|&&id| id >= np).map(|id| (c, id)))
    {
        return Err(invalid(format!(
            "cell {c} refers to point {id} but the mesh has {np} points"
        )));
    }

    // Reserve the whole output once: base64 payloads plus generous room for the XML.
    let fields = point_data.iter().chain(cell_data);
    let payload = b64_len(np * 24)
        + b64_len(nc * 32) * 2
        + b64_len(nc)
        + fields
            .clone()
            .map(|f| b64_len(f.data.len() * if is_vector(f) { 24 } else { 8 }))
            .sum::<usize>();
    let names: usize = fields.map(|f| 6 * f.name.len() + 128).sum();
    let mut out = String::with_capacity(payload + names + 1024);

    out.push_str(concat!(
        "<?xml version=\"1.0\"?>\n",
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" ",
        "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n",
        "  <UnstructuredGrid>\n"
    ));
    let _ = writeln!(out, "    <Piece NumberOfPoints=\"{np}\" NumberOfCells=\"{nc}\">");
    write_fields(&mut out, "PointData", point_data)?;
    write_fields(&mut out, "CellData", cell_data)?;

    out.push_str("      <Points>\n");
    let mut enc = array_start(&mut out, "Float64", None, 3, np * 24)?;
    for p in mesh.points {
        enc.f64s(&[p[0], p[1], 0.0]);
    }
    array_end(enc);
    out.push_str("      </Points>\n      <Cells>\n");
    let mut enc = array_start(&mut out, "Int64", Some("connectivity"), 1, nc * 32)?;
    for c in mesh.cells {
        for &id in c {
            enc.push(&(id as i64).to_le_bytes());
        }
    }
    array_end(enc);
    let mut enc = array_start(&mut out, "Int64", Some("offsets"), 1, nc * 8)?;
    for i in 1..=nc {
        enc.push(&(4 * i as i64).to_le_bytes());
    }
    array_end(enc);
    let mut enc = array_start(&mut out, "UInt8", Some("types"), 1, nc)?;
    for _ in 0..nc {
        enc.push(&[VTK_QUAD]);
    }
    array_end(enc);
    out.push_str(concat!(
        "      </Cells>\n",
        "    </Piece>\n",
        "  </UnstructuredGrid>\n",
        "</VTKFile>\n"
    ));
    write_atomic(path, out.as_bytes())
}

fn is_vector(f: &NamedField) -> bool {
    matches!(f.data, FieldData::Vector2(_))
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

fn check_lengths(kind: &str, fields: &[NamedField], n: usize, what: &str) -> io::Result<()> {
    for f in fields {
        if f.data.len() != n {
            return Err(invalid(format!(
                "{kind} field \"{}\" has {} values but the mesh has {n} {what}",
                f.name,
                f.data.len()
            )));
        }
    }
    Ok(())
}

fn write_fields(out: &mut String, tag: &str, fields: &[NamedField]) -> io::Result<()> {
    if fields.is_empty() {
        return Ok(());
    }
    let _ = writeln!(out, "      <{tag}>");
    for f in fields {
        match f.data {
            FieldData::Scalar(v) => {
                let mut enc = array_start(out, "Float64", Some(f.name), 1, v.len() * 8)?;
                enc.f64s(v);
                array_end(enc);
            }
            FieldData::Vector2(v) => {
                let mut enc = array_start(out, "Float64", Some(f.name), 3, v.len() * 24)?;
                for x in v {
                    enc.f64s(&[x[0], x[1], 0.0]);
                }
                array_end(enc);
            }
        }
    }
    let _ = writeln!(out, "      </{tag}>");
    Ok(())
}

/// Opens a `<DataArray>` and returns an encoder already holding the byte-count header.
fn array_start<'o>(
    out: &'o mut String,
    ty: &str,
    name: Option<&str>,
    comps: usize,
    nbytes: usize,
) -> io::Result<Base64<'o>> {
    let header = u32::try_from(nbytes).map_err(|_| {
        invalid(format!(
            "array \"{}\" has {nbytes} bytes, more than a UInt32 header can describe",
            name.unwrap_or("Points")
        ))
    })?;
    let _ = write!(out, "        <DataArray type=\"{ty}\"");
    if let Some(name) = name {
        out.push_str(" Name=\"");
        xml_escape_into(out, name);
        out.push('"');
    }
    let _ = write!(out, " NumberOfComponents=\"{comps}\" format=\"binary\">\n          ");
    let mut enc = Base64::new(out);
    enc.push(&header.to_le_bytes());
    Ok(enc)
}

fn array_end(enc: Base64) {
    let out = enc.finish();
    out.push_str("\n        </DataArray>\n");
}

/// Base64 length (with padding) of `n` bytes plus the 4-byte header.
fn b64_len(n: usize) -> usize {
    (n + 4).div_ceil(3) * 4 + 64
}

/// Streaming RFC 4648 base64 (the `base64` crate's standard alphabet, padded) appending to
/// a `String`, so values can be fed one at a time without a staging buffer.
struct Base64<'o> {
    enc: EncoderStringWriter<'static, GeneralPurpose, &'o mut String>,
}

impl<'o> Base64<'o> {
    fn new(out: &'o mut String) -> Self {
        Base64 {
            enc: EncoderStringWriter::from_consumer(out, &STANDARD),
        }
    }

    fn f64s(&mut self, values: &[f64]) {
        for v in values {
            self.push(&v.to_le_bytes());
        }
    }

    fn push(&mut self, bytes: &[u8]) {
        self.enc.write_all(bytes).expect("appending to a String cannot fail");
    }

    /// Flushes the last partial group with `=` padding and returns the output.
    fn finish(self) -> &'o mut String {
        self.enc.into_inner()
    }
}

/// Escapes text for an XML attribute value. Whitespace controls become character
/// references (so they survive attribute normalisation); other C0 controls, which
/// XML 1.0 forbids outright, become U+FFFD.
fn xml_escape_into(out: &mut String, s: &str) {
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' | '\n' | '\r' => {
                let _ = write!(out, "&#{};", u32::from(ch));
            }
            c if (c as u32) < 0x20 => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
}

/// A .pvd collection that is rewritten (atomically) every time a step is added, so an interrupted run still leaves a valid file.
#[derive(Debug, Clone)]
pub struct PvdCollection {
    path: PathBuf,
    /// (time, file name as written into the pvd), in insertion order.
    steps: Vec<(f64, String)>,
}

impl PvdCollection {
    /// Starts an empty collection; nothing is written until the first [`add`](Self::add).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        PvdCollection {
            path: path.into(),
            steps: Vec::new(),
        }
    }

    /// The times in the collection, in insertion order.
    pub fn times(&self) -> Vec<f64> {
        self.steps.iter().map(|(t, _)| *t).collect()
    }

    /// Holds `steps` as if [`add`](Self::add) had added each (time, file), without
    /// writing: the collection of a run continued from a checkpoint, whose files exist.
    pub fn restore(&mut self, steps: impl IntoIterator<Item = (f64, PathBuf)>) {
        let dir = self.path.parent().unwrap_or(Path::new("")).to_path_buf();
        self.steps = steps
            .into_iter()
            .map(|(t, file)| (t, pvd_file_name(&file, &dir)))
            .collect();
    }

    /// `file` is stored relative to the pvd's folder when it lies inside it.
    ///
    /// Otherwise its absolute path is stored. A non-finite `time` is `InvalidInput`;
    /// if writing fails the step is not kept.
    pub fn add(&mut self, time: f64, file: &Path) -> io::Result<()> {
        if !time.is_finite() {
            return Err(invalid(format!(
                "pvd time {time} for \"{}\" is not finite",
                file.display()
            )));
        }
        let dir = self.path.parent().unwrap_or(Path::new(""));
        self.steps.push((time, pvd_file_name(file, dir)));
        let result = write_atomic(&self.path, self.render().as_bytes());
        if result.is_err() {
            self.steps.pop();
        }
        result
    }

    fn render(&self) -> String {
        let mut out = String::with_capacity(160 + self.steps.len() * 96);
        out.push_str(concat!(
            "<?xml version=\"1.0\"?>\n",
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n",
            "  <Collection>\n"
        ));
        for (time, file) in &self.steps {
            // `{:?}` is the shortest round-trip form and uses an exponent for tiny/huge values.
            let _ = write!(out, "    <DataSet timestep=\"{time:?}\" group=\"\" part=\"0\" file=\"");
            xml_escape_into(&mut out, file);
            out.push_str("\"/>\n");
        }
        out.push_str("  </Collection>\n</VTKFile>\n");
        out
    }
}

/// `file` relative to `dir` (with `/` separators) when it lies inside it, else absolute.
fn pvd_file_name(file: &Path, dir: &Path) -> String {
    let inside = |f: &Path, d: &Path| {
        f.strip_prefix(d)
            .ok()
            .filter(|r| r.components().all(|c| matches!(c, Component::Normal(_))))
            .filter(|r| r.components().next().is_some())
            .map(|r| {
                r.components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect::<Vec<_>>()
                    .join("/")
            })
    };
    if let Some(rel) = inside(file, dir) {
        return rel;
    }
    let abs_file = std::path::absolute(file).unwrap_or_else(|_| file.to_path_buf());
    let abs_dir = if dir.as_os_str().is_empty() {
        std::env::current_dir().ok()
    } else {
        std::path::absolute(dir).ok()
    };
    abs_dir
        .and_then(|d| inside(&abs_file, &d))
        .unwrap_or_else(|| abs_file.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use std::fs;

    /// A fresh, empty folder under the system temp dir, removed on drop unless
    /// `BENTOFRAC_VTU_KEEP` is set (to open test output in ParaView/meshio).
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(tag: &str) -> Self {
            let p = std::env::temp_dir().join(format!("bentofrac-vtu-{}-{tag}", std::process::id()));
            let _ = fs::remove_dir_all(&p);
            fs::create_dir_all(&p).unwrap();
            TempDir(p)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            if std::env::var_os("BENTOFRAC_VTU_KEEP").is_some() {
                eprintln!("kept {}", self.0.display());
                return;
            }
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn b64(bytes: &[u8]) -> String {
        let mut s = String::new();
        let mut enc = Base64::new(&mut s);
        enc.push(bytes);
        enc.finish();
        s
    }

    /// The standard alphabet, for an independent decoder of what the encoder wrote.
    const B64_ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    fn b64_decode(s: &str) -> Vec<u8> {
        let val = |c: u8| B64_ALPHABET.iter().position(|&a| a == c).unwrap() as u32;
        let s: Vec<u8> = s.bytes().filter(|c| !c.is_ascii_whitespace()).collect();
        assert_eq!(s.len() % 4, 0, "base64 length");
        let mut out = Vec::new();
        for q in s.chunks(4) {
            let pad = q.iter().filter(|&&c| c == b'=').count();
            let n = q[..4 - pad].iter().fold(0u32, |acc, &c| (acc << 6) | val(c)) << (6 * pad);
            // Strict RFC 4648: bits left over before the padding must be zero.
            let unused = [0, 0xFF, 0xFFFF][pad];
            assert_eq!(n & unused, 0, "non-canonical base64 group {q:?}");
            out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
        }
        out
    }

    fn xml_unescape(s: &str) -> String {
        s.replace("&quot;", "\"")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&#9;", "\t")
            .replace("&#10;", "\n")
            .replace("&#13;", "\r")
            .replace("&amp;", "&")
    }

    /// All `key="value"` attributes in `tag` (the text of one start tag).
    fn attrs(tag: &str) -> HashMap<String, String> {
        let mut m = HashMap::new();
        let mut rest = tag;
        while let Some(eq) = rest.find("=\"") {
            let key = rest[..eq].rsplit(' ').next().unwrap().to_string();
            let after = &rest[eq + 2..];
            let end = after.find('"').unwrap();
            m.insert(key, xml_unescape(&after[..end]));
            rest = &after[end + 1..];
        }
        m
    }

    /// Minimal well-formedness check: balanced tags, quoted attributes, no raw `<`/`&`.
    fn assert_well_formed(xml: &str) {
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n"));
        let mut stack: Vec<&str> = Vec::new();
        let mut rest = &xml[xml.find("?>").unwrap() + 2..];
        while let Some(lt) = rest.find('<') {
            let text = &rest[..lt];
            assert!(!text.contains('>'), "stray '>' in text");
            for (i, _) in text.match_indices('&') {
                let r = &text[i..];
                assert!(r.starts_with("&amp;") || r.starts_with("&lt;") || r.starts_with("&gt;"));
            }
            let gt = rest[lt..].find('>').unwrap() + lt;
            let tag = &rest[lt + 1..gt];
            assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes in <{tag}>");
            assert!(!tag.contains('<'), "raw '<' in <{tag}>");
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop(), Some(name), "mismatched </{name}>");
            } else if !tag.ends_with('/') {
                stack.push(tag.split_whitespace().next().unwrap());
            }
            rest = &rest[gt + 1..];
        }
        assert!(stack.is_empty(), "unclosed tags {stack:?}");
        assert!(rest.trim().is_empty());
    }

    struct Array {
        attrs: HashMap<String, String>,
        bytes: Vec<u8>,
    }

    impl Array {
        fn f64s(&self) -> Vec<f64> {
            assert_eq!(self.attrs["type"], "Float64");
            let c = self.bytes.chunks_exact(8);
            c.map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect()
        }
        fn i64s(&self) -> Vec<i64> {
            assert_eq!(self.attrs["type"], "Int64");
            let c = self.bytes.chunks_exact(8);
            c.map(|b| i64::from_le_bytes(b.try_into().unwrap())).collect()
        }
    }

    struct Vtu {
        points: usize,
        cells: usize,
        /// Arrays keyed by "<section>/<Name>" (section: PointData, CellData, Points, Cells).
        arrays: HashMap<String, Array>,
    }

    fn parse_vtu(xml: &str) -> Vtu {
        assert_well_formed(xml);
        assert!(xml.contains("header_type=\"UInt32\""));
        assert!(xml.contains("byte_order=\"LittleEndian\""));
        let start = xml.find("<Piece").unwrap();
        let piece = attrs(&xml[start..start + xml[start..].find('>').unwrap()]);
        let mut arrays = HashMap::new();
        for section in ["PointData", "CellData", "Points", "Cells"] {
            let Some(start) = xml.find(&format!("<{section}>")) else {
                continue;
            };
            let end = xml.find(&format!("</{section}>")).unwrap();
            let mut body = &xml[start..end];
            while let Some(i) = body.find("<DataArray") {
                let gt = body[i..].find('>').unwrap() + i;
                let a = attrs(&body[i..gt]);
                assert_eq!(a["format"], "binary");
                let close = body.find("</DataArray>").unwrap();
                let raw = b64_decode(&body[gt + 1..close]);
                let n = u32::from_le_bytes(raw[..4].try_into().unwrap()) as usize;
                assert_eq!(n, raw.len() - 4, "UInt32 header must hold the byte count");
                let name = a.get("Name").cloned().unwrap_or_default();
                let bytes = raw[4..].to_vec();
                arrays.insert(format!("{section}/{name}"), Array { attrs: a, bytes });
                body = &body[close + 1..];
            }
        }
        Vtu {
            points: piece["NumberOfPoints"].parse().unwrap(),
            cells: piece["NumberOfCells"].parse().unwrap(),
            arrays,
        }
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// 2x1 Q4 elements on [0,2]x[0,1]: nodes 0-1-2 bottom, 3-4-5 top.
    const POINTS: [[f64; 2]; 6] = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0], [1.0, 1.0], [2.0, 1.0]];
    const CELLS: [[usize; 4]; 2] = [[0, 1, 4, 3], [1, 2, 5, 4]];

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(b64(input.as_bytes()), expected, "input {input:?}");
            assert_eq!(b64_decode(expected), input.as_bytes());
        }
    }

    #[test]
    fn base64_streaming_equals_one_shot() {
        // Stale carry bytes must not leak into the final padded group.
        let mut s = String::new();
        let mut enc = Base64::new(&mut s);
        for piece in ["fo", "o", "ba", "rf"] {
            enc.push(piece.as_bytes());
        }
        enc.finish();
        assert_eq!(s, "Zm9vYmFyZg==");

        // Lengths 3k, 3k+1 and 3k+2, fed in pieces of several sizes.
        for len in [354, 355, 356] {
            check_streaming(&(0..len).map(|i| (i * 7 + 3) as u8).collect::<Vec<_>>());
        }
    }

    fn check_streaming(data: &[u8]) {
        let whole = b64(data);
        for split in [1, 2, 5, 7, 8] {
            let mut s = String::new();
            let mut enc = Base64::new(&mut s);
            for c in data.chunks(split) {
                enc.push(c);
            }
            enc.finish();
            assert_eq!(s, whole, "{} bytes in chunks of {split}", data.len());
        }
        assert_eq!(b64_decode(&whole), data);
    }

    #[test]
    fn vtu_round_trips_point_and_cell_fields() {
        let tmp = TempDir::new("roundtrip");
        let path = tmp.0.join("x.vtu");
        let temp: Vec<f64> = vec![0.5, -1.25, 3.0e-300, f64::NAN, f64::INFINITY, -0.0];
        let disp: Vec<[f64; 2]> = (0..6).map(|i| [i as f64 * 0.1, -(i as f64) / 3.0]).collect();
        let damage = [0.25, f64::NEG_INFINITY];
        let mesh = VtuMesh {
            points: &POINTS,
            cells: &CELLS,
        };
        let pd = [
            NamedField {
                name: "temperature",
                data: FieldData::Scalar(&temp),
            },
            NamedField {
                name: "u <x&y> \"disp\"",
                data: FieldData::Vector2(&disp),
            },
        ];
        let cd = [NamedField {
            name: "damage",
            data: FieldData::Scalar(&damage),
        }];
        write_vtu(&path, &mesh, &pd, &cd).unwrap();

        let xml = fs::read_to_string(&path).unwrap();
        assert!(xml.contains("Name=\"u &lt;x&amp;y&gt; &quot;disp&quot;\""));
        let v = parse_vtu(&xml);
        assert_eq!((v.points, v.cells), (6, 2));
        assert_eq!(v.arrays.len(), 7);

        let pts = &v.arrays["Points/"];
        assert_eq!(pts.attrs["NumberOfComponents"], "3");
        let want: Vec<f64> = POINTS.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
        assert!(same_bits(&pts.f64s(), &want));

        let conn = v.arrays["Cells/connectivity"].i64s();
        assert_eq!(conn, [0, 1, 4, 3, 1, 2, 5, 4]);
        assert_eq!(v.arrays["Cells/offsets"].i64s(), [4, 8]);
        let types = &v.arrays["Cells/types"];
        assert_eq!(types.attrs["type"], "UInt8");
        assert_eq!(types.bytes, [9, 9]);

        let t = &v.arrays["PointData/temperature"];
        assert_eq!(t.attrs["NumberOfComponents"], "1");
        assert!(same_bits(&t.f64s(), &temp), "NaN/inf must be kept bit-exact");

        let u = &v.arrays["PointData/u <x&y> \"disp\""];
        assert_eq!(u.attrs["NumberOfComponents"], "3");
        let want: Vec<f64> = disp.iter().flat_map(|d| [d[0], d[1], 0.0]).collect();
        assert!(same_bits(&u.f64s(), &want));

        assert!(same_bits(&v.arrays["CellData/damage"].f64s(), &damage));
        assert_eq!(entries(&tmp.0), ["x.vtu"]);
    }

    #[test]
    fn data_array_decodes_with_the_base64_crate() {
        use base64::Engine as _;
        let tmp = TempDir::new("crate-decode");
        let path = tmp.0.join("p.vtu");
        let p: Vec<f64> = vec![1.5, -2.0e-7, f64::MAX, f64::NAN, 0.1, 3.0];
        let mesh = VtuMesh {
            points: &POINTS,
            cells: &CELLS,
        };
        let pd = [NamedField {
            name: "p",
            data: FieldData::Scalar(&p),
        }];
        write_vtu(&path, &mesh, &pd, &[]).unwrap();
        let xml = fs::read_to_string(&path).unwrap();
        let open = xml.find("<DataArray type=\"Float64\" Name=\"p\"").unwrap();
        let start = open + xml[open..].find('>').unwrap() + 1;
        let end = start + xml[start..].find("</DataArray>").unwrap();
        let raw = STANDARD.decode(xml[start..end].trim()).unwrap();
        assert_eq!(u32::from_le_bytes(raw[..4].try_into().unwrap()) as usize, 8 * p.len());
        let got: Vec<f64> = raw[4..]
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
            .collect();
        assert!(same_bits(&got, &p));
    }

    #[test]
    fn length_mismatch_is_invalid_input_naming_the_field() {
        let tmp = TempDir::new("mismatch");
        let path = tmp.0.join("bad.vtu");
        let mesh = VtuMesh {
            points: &POINTS,
            cells: &CELLS,
        };
        let short = [1.0; 5];
        let pd = [NamedField {
            name: "pressure",
            data: FieldData::Scalar(&short),
        }];
        let e = write_vtu(&path, &mesh, &pd, &[]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        let msg = e.to_string();
        assert!(
            msg.contains("pressure") && msg.contains('5') && msg.contains('6'),
            "{msg}"
        );

        let vec3 = [[0.0; 2]; 3];
        let cd = [NamedField {
            name: "stress_xy",
            data: FieldData::Vector2(&vec3),
        }];
        let e = write_vtu(&path, &mesh, &[], &cd).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        let msg = e.to_string();
        assert!(
            msg.contains("stress_xy") && msg.contains('3') && msg.contains('2'),
            "{msg}"
        );

        let bad_cells = [[0, 1, 6, 3]];
        let bad = VtuMesh {
            points: &POINTS,
            cells: &bad_cells,
        };
        let e = write_vtu(&path, &bad, &[], &[]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(entries(&tmp.0).is_empty(), "nothing may be written on error");
    }

    #[test]
    fn empty_mesh_is_still_a_valid_file() {
        let tmp = TempDir::new("empty");
        let path = tmp.0.join("e.vtu");
        let mesh = VtuMesh {
            points: &[],
            cells: &[],
        };
        write_vtu(&path, &mesh, &[], &[]).unwrap();
        let v = parse_vtu(&fs::read_to_string(&path).unwrap());
        assert_eq!((v.points, v.cells), (0, 0));
        assert!(v.arrays.values().all(|a| a.bytes.is_empty()));
    }

    #[test]
    fn large_mesh_round_trips() {
        let tmp = TempDir::new("large");
        let path = tmp.0.join("big.vtu");
        let (nx, ny) = (499, 399); // 500 * 400 = 200k points
        let points: Vec<[f64; 2]> = (0..=ny)
            .flat_map(|j| (0..=nx).map(move |i| [i as f64, j as f64]))
            .collect();
        let cells: Vec<[usize; 4]> = (0..ny)
            .flat_map(|j| {
                (0..nx).map(move |i| {
                    let a = j * (nx + 1) + i;
                    [a, a + 1, a + nx + 2, a + nx + 1]
                })
            })
            .collect();
        let s: Vec<f64> = points.iter().map(|p| p[0] * p[1]).collect();
        let u: Vec<[f64; 2]> = points.iter().map(|p| [p[1], -p[0]]).collect();
        let mesh = VtuMesh {
            points: &points,
            cells: &cells,
        };
        let pd = [
            NamedField {
                name: "s",
                data: FieldData::Scalar(&s),
            },
            NamedField {
                name: "u",
                data: FieldData::Vector2(&u),
            },
        ];
        write_vtu(&path, &mesh, &pd, &[]).unwrap();
        let v = parse_vtu(&fs::read_to_string(&path).unwrap());
        assert_eq!((v.points, v.cells), (200_000, cells.len()));
        assert!(same_bits(&v.arrays["PointData/s"].f64s(), &s));
        assert_eq!(v.arrays["Cells/offsets"].i64s().last(), Some(&(4 * cells.len() as i64)));
    }

    #[test]
    fn pvd_lists_steps_in_order_with_relative_names_and_stays_valid() {
        let tmp = TempDir::new("pvd");
        let out = tmp.0.join("results");
        fs::create_dir_all(out.join("steps")).unwrap();
        let mut pvd = PvdCollection::new(out.join("run.pvd"));
        let times = [0.0, 0.5, 1.0e-7, 2.5e12];
        let mut expect = Vec::new();
        for (k, &t) in times.iter().enumerate() {
            let file = if k == 2 {
                out.join("a&b.vtu") // needs escaping in the pvd
            } else {
                out.join("steps").join(format!("step_{k:04}.vtu"))
            };
            fs::write(&file, b"").unwrap();
            pvd.add(t, &file).unwrap();
            expect.push((t, file.strip_prefix(&out).unwrap().to_str().unwrap().to_string()));

            let xml = fs::read_to_string(out.join("run.pvd")).unwrap();
            assert_well_formed(&xml);
            assert!(xml.contains("<VTKFile type=\"Collection\""));
            let got: Vec<(f64, String)> = xml
                .match_indices("<DataSet")
                .map(|(i, _)| {
                    let a = attrs(&xml[i..i + xml[i..].find("/>").unwrap()]);
                    (a["timestep"].parse().unwrap(), a["file"].clone())
                })
                .collect();
            assert_eq!(got, expect, "after add #{k}");
        }
        assert!(fs::read_to_string(out.join("run.pvd")).unwrap().contains("a&amp;b.vtu"));
        assert_eq!(entries(&out), ["a&b.vtu", "run.pvd", "steps"]);

        let e = pvd.add(f64::NAN, &out.join("x.vtu")).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        let xml = fs::read_to_string(out.join("run.pvd")).unwrap();
        assert_eq!(xml.matches("<DataSet").count(), times.len());
    }

    #[test]
    fn pvd_file_names_relative_only_inside_folder() {
        let cwd = std::env::current_dir().unwrap();
        assert_eq!(pvd_file_name(Path::new("out/s/a.vtu"), Path::new("out")), "s/a.vtu");
        assert_eq!(pvd_file_name(Path::new("out/a.vtu"), Path::new("")), "out/a.vtu");
        assert_eq!(pvd_file_name(&cwd.join("out/a.vtu"), Path::new("out")), "a.vtu");
        assert_eq!(pvd_file_name(Path::new("out/a.vtu"), &cwd.join("out")), "a.vtu");
        let outside = pvd_file_name(Path::new("other/a.vtu"), Path::new("out"));
        assert_eq!(Path::new(&outside), cwd.join("other/a.vtu"));
        let up = pvd_file_name(Path::new("out/../a.vtu"), Path::new("out"));
        assert!(Path::new(&up).is_absolute(), "{up}");
    }
}
