//! Reading back the ParaView files this program writes: the datasets of a `.pvd`
//! collection and one `Float64` array of a `.vtu` (inline base64 with a `UInt32` byte
//! count, as [`super::vtu::write_vtu`] writes it). Not a general VTK reader.

use std::path::{Path, PathBuf};

use base64::engine::general_purpose::STANDARD;
use base64::Engine as _;

use super::read::ReadError;

fn read_text(path: &Path) -> Result<String, ReadError> {
    std::fs::read_to_string(path).map_err(|e| ReadError::content(path, format!("cannot be read: {e}")))
}

/// The value of `key="…"` in an XML tag's text.
fn attribute<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {key}=\""))? + key.len() + 3;
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// The datasets of a collection, as (time, file beside the collection), in its order.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>, ReadError> {
    let text = read_text(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::new();
    for tag in text.split('<').filter(|t| t.starts_with("DataSet ")) {
        let (Some(t), Some(file)) = (attribute(tag, "timestep"), attribute(tag, "file")) else {
            return Err(ReadError::content(
                path,
                format!("a DataSet without timestep or file: <{tag}"),
            ));
        };
        let t: f64 = t
            .parse()
            .map_err(|_| ReadError::content(path, format!("timestep \"{t}\" is not a number")))?;
        out.push((t, dir.join(file)));
    }
    Ok(out)
}

/// The `Float64` array `name` of a VTU this program wrote: its number of components and
/// its values (component-interleaved, one tuple per point or cell).
pub fn read_vtu_array(path: &Path, name: &str) -> Result<(usize, Vec<f64>), ReadError> {
    let text = read_text(path)?;
    let bad = |m: String| ReadError::content(path, m);
    let key = format!(" Name=\"{name}\"");
    let at = text
        .match_indices("<DataArray ")
        .map(|(i, _)| i)
        .find(|&i| text[i..].split('>').next().is_some_and(|tag| tag.contains(&key)))
        .ok_or_else(|| bad(format!("no DataArray named \"{name}\"")))?;
    let tag_len = text[at..]
        .find('>')
        .ok_or_else(|| bad(format!("array \"{name}\": unterminated tag")))?;
    let tag = &text[at..at + tag_len];
    if attribute(tag, "type") != Some("Float64") || attribute(tag, "format") != Some("binary") {
        return Err(bad(format!("array \"{name}\" is not binary Float64: <{tag}>")));
    }
    let comps: usize = attribute(tag, "NumberOfComponents")
        .unwrap_or("1")
        .parse()
        .map_err(|_| bad(format!("array \"{name}\": bad NumberOfComponents")))?;
    let body_start = at + tag_len + 1;
    let body_len = text[body_start..]
        .find("</DataArray>")
        .ok_or_else(|| bad(format!("array \"{name}\" has no closing tag")))?;
    let payload: String = text[body_start..body_start + body_len]
        .chars()
        .filter(|c| !c.is_ascii_whitespace())
        .collect();
    let bytes = STANDARD
        .decode(payload)
        .map_err(|e| bad(format!("array \"{name}\": base64: {e}")))?;
    let (header, data) = bytes
        .split_first_chunk::<4>()
        .ok_or_else(|| bad(format!("array \"{name}\" is shorter than its header")))?;
    let n = u32::from_le_bytes(*header) as usize;
    if n != data.len() || !n.is_multiple_of(8 * comps.max(1)) {
        return Err(bad(format!(
            "array \"{name}\": header says {n} bytes, {} follow, {comps} components of 8 bytes",
            data.len()
        )));
    }
    let values = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    Ok((comps, values))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::vtu::{write_vtu, FieldData, NamedField, PvdCollection, VtuMesh};

    #[test]
    fn arrays_and_collections_read_back_what_was_written() {
        let dir = std::env::temp_dir().join(format!("bentofrac-read-vtu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let nodes = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [2.0, 0.0], [2.0, 1.0]];
        let cells = [[0, 1, 2, 3], [1, 4, 5, 2]];
        let p = [1.5, -2.0, 3.25e-7, 4.0, 5.0, f64::MAX];
        let q = [[1.0, -1e-12], [0.5, 7.0]];
        let mesh = VtuMesh {
            points: &nodes,
            cells: &cells,
        };
        let points = [NamedField {
            name: "pg",
            data: FieldData::Scalar(&p),
        }];
        let cell_data = [NamedField {
            name: "gas_flux",
            data: FieldData::Vector2(&q),
        }];
        let mut pvd = PvdCollection::new(dir.join("fields.pvd"));
        for (i, t) in [0.0, 1234.5678].into_iter().enumerate() {
            let file = dir.join(format!("step_{i}.vtu"));
            write_vtu(&file, &mesh, &points, &cell_data).unwrap();
            pvd.add(t, &file).unwrap();
        }
        let sets = read_pvd(&dir.join("fields.pvd")).unwrap();
        assert_eq!(
            sets,
            vec![(0.0, dir.join("step_0.vtu")), (1234.5678, dir.join("step_1.vtu"))]
        );
        assert_eq!(read_vtu_array(&sets[1].1, "pg").unwrap(), (1, p.to_vec()));
        // Two-component vectors are written with a zero z.
        let (comps, flux) = read_vtu_array(&sets[1].1, "gas_flux").unwrap();
        assert_eq!((comps, flux), (3, vec![1.0, -1e-12, 0.0, 0.5, 7.0, 0.0]));
        let err = read_vtu_array(&sets[0].1, "sw").unwrap_err().to_string();
        assert!(
            err.contains("step_0.vtu") && err.contains("no DataArray named \"sw\""),
            "{err}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
