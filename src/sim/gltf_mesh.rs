//! glTF 2.0 meshes (`.glb`, and `.gltf` with its buffers in `.bin` files or `data:` URIs), read
//! with the `gltf` crate into triangle lists in the file's own frame: every node of the default
//! scene (or of every scene, if none is the default) placed by its transform, every triangle
//! primitive (lists, strips and fans) kept, points and lines left out. glTF's +Y-up convention is
//! not turned into URDF's +Z-up: a URDF's mesh is read in its link's frame as RViz and Gazebo
//! (through assimp) read it.

use std::path::Path;

use base64::Engine as _;
use gltf::buffer::Source;
use gltf::mesh::Mode;
use nalgebra::{Matrix4, Point3};

/// One mesh's vertices (m, in the file's frame) and triangles (indices into them).
pub type Triangles = (Vec<[f32; 3]>, Vec<[u32; 3]>);

/// Whether `path` names a glTF file (`.glb` or `.gltf`, any case).
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("glb") || e.eq_ignore_ascii_case("gltf"))
}

/// The triangles of the glTF file at `path`, one part per primitive; the message names what is
/// wrong (the caller adds the file).
pub fn read(path: &Path) -> Result<Vec<Triangles>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot be read: {e}"))?;
    let file = gltf::Gltf::from_slice(&bytes).map_err(|e| format!("is not glTF 2.0: {e}"))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let buffers = file
        .document
        .buffers()
        .map(|b| {
            let data = match b.source() {
                Source::Bin => file
                    .blob
                    .clone()
                    .ok_or("names a binary chunk it does not have")?,
                Source::Uri(uri) => buffer_at(uri, folder)?,
            };
            if data.len() < b.length() {
                return Err(format!(
                    "buffer {} holds {} bytes, less than the {} it declares",
                    b.index(),
                    data.len(),
                    b.length()
                ));
            }
            Ok(data)
        })
        .collect::<Result<Vec<_>, String>>()?;
    let scenes: Vec<gltf::Scene> = match file.document.default_scene() {
        Some(scene) => vec![scene],
        None => file.document.scenes().collect(),
    };
    let mut parts = Vec::new();
    for scene in scenes {
        for node in scene.nodes() {
            collect(&node, &Matrix4::identity(), &buffers, &mut parts, 0)?;
        }
    }
    Ok(parts)
}

/// The bytes of a buffer `uri`: a `data:` URI's base64 payload, or a file beside the glTF.
fn buffer_at(uri: &str, folder: &Path) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or("has a data: URI that is not base64")?;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("has a data: URI that is not base64: {e}"));
    }
    let file = folder.join(uri);
    std::fs::read(&file).map_err(|e| format!("names buffer {}: {e}", file.display()))
}

/// Node trees deeper than this are refused (a loop the format forbids, or a hostile file).
const MAX_DEPTH: usize = 256;

/// Adds the triangles of `node` and its children, placed by `parent · node transform`.
fn collect(
    node: &gltf::Node,
    parent: &Matrix4<f32>,
    buffers: &[Vec<u8>],
    parts: &mut Vec<Triangles>,
    depth: usize,
) -> Result<(), String> {
    if depth > MAX_DEPTH {
        return Err(format!("nests nodes deeper than {MAX_DEPTH}"));
    }
    let local = node.transform().matrix();
    let world = parent * Matrix4::from_fn(|r, c| local[c][r]);
    if let Some(mesh) = node.mesh() {
        for primitive in mesh.primitives() {
            let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let Some(positions) = reader.read_positions() else {
                continue;
            };
            let vertices: Vec<[f32; 3]> = positions
                .map(|p| {
                    let q = world.transform_point(&Point3::new(p[0], p[1], p[2]));
                    [q.x, q.y, q.z]
                })
                .collect();
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..vertices.len() as u32).collect(),
            };
            let triangles = match primitive.mode() {
                Mode::Triangles => indices
                    .chunks_exact(3)
                    .map(|t| [t[0], t[1], t[2]])
                    .collect(),
                Mode::TriangleStrip => (2..indices.len())
                    .map(|k| {
                        let (a, b) = if k % 2 == 0 {
                            (k - 2, k - 1)
                        } else {
                            (k - 1, k - 2)
                        };
                        [indices[a], indices[b], indices[k]]
                    })
                    .collect(),
                Mode::TriangleFan => (2..indices.len())
                    .map(|k| [indices[0], indices[k - 1], indices[k]])
                    .collect(),
                _ => continue,
            };
            parts.push((vertices, triangles));
        }
    }
    for child in node.children() {
        collect(&child, &world, buffers, parts, depth + 1)?;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A tetrahedron's four vertices (m) and faces.
    const TETRA: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.0, 0.1],
    ];
    const FACES: [u16; 12] = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];

    /// The buffer (positions, then indices) and the glTF JSON of a tetrahedron under a node
    /// translated by (1, 0, 0) whose child, scaled by 2, holds the mesh; `buffer` is the JSON
    /// of the one buffer (`{"byteLength": …}` plus its `uri`, if any).
    fn document(buffer: &str) -> (Vec<u8>, String) {
        let mut bin: Vec<u8> = TETRA
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        bin.extend(FACES.iter().flat_map(|i| i.to_le_bytes()));
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
            "nodes":[{{"translation":[1,0,0],"children":[1]}},{{"scale":[2,2,2],"mesh":0}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
            "buffers":[{buffer}],
            "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":24}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[0.1,0.1,0.1]}},
                         {{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}}]}}"#
        );
        (bin, json)
    }

    /// A binary glTF (`.glb`) of [`document`].
    pub(crate) fn glb() -> Vec<u8> {
        let (mut bin, json) = document(r#"{"byteLength":72}"#);
        let mut json = json.into_bytes();
        while json.len() % 4 != 0 {
            json.push(b' ');
        }
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::new();
        out.extend(b"glTF");
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(0x4E4F_534Au32.to_le_bytes());
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(0x004E_4942u32.to_le_bytes());
        out.extend(bin);
        out
    }

    fn expect_tetra(parts: &[Triangles]) {
        assert_eq!(parts.len(), 1);
        let (vertices, triangles) = &parts[0];
        for (got, want) in vertices.iter().zip(TETRA) {
            let want = [1.0 + 2.0 * want[0], 2.0 * want[1], 2.0 * want[2]];
            assert!(
                got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-6),
                "{got:?} against {want:?}"
            );
        }
        assert_eq!(triangles.len(), 4);
        assert_eq!(triangles[0], [0, 2, 1]);
    }

    #[test]
    fn a_glb_and_a_gltf_with_external_or_embedded_buffers_read_alike() {
        let dir = tempfile::tempdir().unwrap();
        let binary = dir.path().join("t.glb");
        std::fs::write(&binary, glb()).unwrap();
        expect_tetra(&read(&binary).unwrap());
        let (bin, json) = document(r#"{"byteLength":72,"uri":"t.bin"}"#);
        std::fs::write(dir.path().join("t.bin"), &bin).unwrap();
        let external = dir.path().join("external.gltf");
        std::fs::write(&external, json).unwrap();
        expect_tetra(&read(&external).unwrap());
        let uri = format!(
            r#"{{"byteLength":72,"uri":"data:application/octet-stream;base64,{}"}}"#,
            base64::engine::general_purpose::STANDARD.encode(&bin)
        );
        let embedded = dir.path().join("embedded.GLTF");
        std::fs::write(&embedded, document(&uri).1).unwrap();
        assert!(is_gltf(&embedded));
        expect_tetra(&read(&embedded).unwrap());
    }

    #[test]
    fn broken_gltf_files_are_named_for_what_is_wrong() {
        let dir = tempfile::tempdir().unwrap();
        let cut = dir.path().join("cut.glb");
        let bytes = glb();
        std::fs::write(&cut, &bytes[..bytes.len() - 30]).unwrap();
        let e = crate::sim::mesh::load(&cut, [1.0; 3]).err().unwrap();
        assert!(e.contains("cut.glb"), "{e}");
        let missing = dir.path().join("missing.gltf");
        std::fs::write(
            &missing,
            document(r#"{"byteLength":72,"uri":"gone.bin"}"#).1,
        )
        .unwrap();
        let e = crate::sim::mesh::load(&missing, [1.0; 3]).err().unwrap();
        assert!(e.contains("missing.gltf") && e.contains("gone.bin"), "{e}");
        let text = dir.path().join("text.glb");
        std::fs::write(&text, "solid nothing").unwrap();
        let e = crate::sim::mesh::load(&text, [1.0; 3]).err().unwrap();
        assert!(e.contains("text.glb") && e.contains("glTF"), "{e}");
        // Scaled like any mesh: the URDF's scale applies after the file's own transforms.
        let binary = dir.path().join("t.glb");
        std::fs::write(&binary, bytes).unwrap();
        let mesh = crate::sim::mesh::load(&binary, [0.5, 1.0, 1.0]).unwrap();
        assert!((mesh.vertices[0][0] - 0.5).abs() < 1e-6);
        assert!(!mesh.hull.is_empty());
    }
}
