//! Meshes of real robot descriptions: resolving a URDF's mesh URI (`package://NAME/…` through
//! package paths and `ROS_PACKAGE_PATH`, `file://…`, or a path relative to the URDF) and loading
//! STL, OBJ and COLLADA files with mesh-loader, and glTF (`.glb`, `.gltf`) with the `gltf` crate
//! ([`crate::sim::gltf_mesh`]), into one triangle mesh, scaled by the URDF's `scale`.
//!
//! Collisions use the convex hull of a mesh's vertices (parry's quickhull, computed once per
//! mesh when the scene is built), exact for convex links; a concave mesh (volume under
//! [`CONCAVE_BELOW`] of its hull's) collides as a V-HACD convex decomposition instead. Visuals
//! draw the triangles.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A triangle mesh in its link's frame (m).
#[derive(Clone)]
pub struct MeshData {
    /// Where it was read from.
    pub source: PathBuf,
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// The vertices of the convex hull (m, f32 as the physics uses them).
    pub hull: Vec<[f32; 3]>,
    /// The collision shape, made once: [`MeshData::collision_shape`].
    shape: std::sync::OnceLock<parry3d::shape::SharedShape>,
}

impl PartialEq for MeshData {
    fn eq(&self, other: &Self) -> bool {
        (&self.source, &self.vertices, &self.triangles, &self.hull)
            == (
                &other.source,
                &other.vertices,
                &other.triangles,
                &other.hull,
            )
    }
}

impl std::fmt::Debug for MeshData {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshData")
            .field("source", &self.source)
            .field("vertices", &self.vertices.len())
            .field("triangles", &self.triangles.len())
            .field("hull", &self.hull.len())
            .finish()
    }
}

/// A collision mesh whose volume is below this fraction of its convex hull's collides as a
/// convex decomposition (a C-shaped wrist housing's hull would fill the space its neighbour turns
/// in); more nearly convex meshes collide as their hull.
pub const CONCAVE_BELOW: f64 = 0.6;
/// The decomposition's voxel resolution and its largest number of parts (parry's VHACD).
const DECOMPOSITION_RESOLUTION: u32 = 32;
const DECOMPOSITION_PARTS: u32 = 16;

impl MeshData {
    /// A mesh of `vertices` and `triangles` read from `source`, with its hull.
    pub fn new(
        source: PathBuf,
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        hull: Vec<[f32; 3]>,
    ) -> Self {
        Self {
            source,
            vertices,
            triangles,
            hull,
            shape: std::sync::OnceLock::new(),
        }
    }

    /// The largest distance of a vertex from the mesh's origin (m).
    pub fn bounding_radius(&self) -> f64 {
        self.vertices
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0, f64::max)
    }

    /// The hull's vertices as parry points.
    pub fn hull_points(&self) -> Vec<parry3d::math::Vector> {
        self.hull
            .iter()
            .map(|v| parry3d::math::Vector::new(v[0], v[1], v[2]))
            .collect()
    }

    /// The volume the closed mesh encloses (m³; meaningless for an open mesh).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| Vector3::from(self.vertices[i as usize]));
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum::<f64>()
            .abs()
    }

    /// The shape the mesh collides as, made on first use and shared after: its convex hull, or
    /// for a markedly concave mesh ([`CONCAVE_BELOW`]) a convex decomposition.
    pub fn collision_shape(&self) -> parry3d::shape::SharedShape {
        self.shape
            .get_or_init(|| {
                let hull = || {
                    parry3d::shape::SharedShape::convex_hull(&self.hull_points()).unwrap_or_else(
                        || parry3d::shape::SharedShape::ball(self.bounding_radius() as f32),
                    )
                };
                let (_, hull_volume) = convex_hull(&self.vertices);
                let volume = self.volume();
                if !(volume > 0.0 && volume < CONCAVE_BELOW * hull_volume) {
                    return hull();
                }
                let points: Vec<parry3d::math::Vector> = self
                    .vertices
                    .iter()
                    .map(|v| parry3d::math::Vector::new(v[0] as f32, v[1] as f32, v[2] as f32))
                    .collect();
                let params = parry3d::transformation::vhacd::VHACDParameters {
                    resolution: DECOMPOSITION_RESOLUTION,
                    max_convex_hulls: DECOMPOSITION_PARTS,
                    ..Default::default()
                };
                let parts = parry3d::shape::SharedShape::convex_decomposition_with_params(
                    &points,
                    &self.triangles,
                    &params,
                );
                match parts.as_compound() {
                    Some(c) if !c.shapes().is_empty() => parts,
                    _ => hull(),
                }
            })
            .clone()
    }
}

/// The convex hull of `vertices` by parry's quickhull: its vertices and volume (m³; 0 when the
/// points span no volume).
fn convex_hull(vertices: &[[f64; 3]]) -> (Vec<[f32; 3]>, f64) {
    let p: Vec<parry3d::math::Vector> = vertices
        .iter()
        .map(|v| parry3d::math::Vector::new(v[0] as f32, v[1] as f32, v[2] as f32))
        .collect();
    if p.len() < 4 {
        return (Vec::new(), 0.0);
    }
    let Ok((hull, triangles)) = parry3d::transformation::try_convex_hull(&p) else {
        return (Vec::new(), 0.0);
    };
    let Some(&o) = hull.first() else {
        return (Vec::new(), 0.0);
    };
    // Σ of signed tetrahedra from the hull's first vertex.
    let volume = triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (
                hull[t[0] as usize] - o,
                hull[t[1] as usize] - o,
                hull[t[2] as usize] - o,
            );
            f64::from(a.dot(b.cross(c))) / 6.0
        })
        .sum::<f64>()
        .abs();
    (hull.iter().map(|v| [v.x, v.y, v.z]).collect(), volume)
}

/// Smallest convex-hull volume of a collision mesh (m³): 1 mm³.
pub const MIN_HULL_VOLUME: f64 = 1e-9;

/// Where `package://NAME/…` URIs point: NAME → the package's folder. Given in the
/// configuration (`scene.package_paths`) and by `--package-path NAME=DIR`; `ROS_PACKAGE_PATH`
/// folders are searched after them (for a folder NAME inside one, or one named NAME).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct PackagePaths(pub BTreeMap<String, PathBuf>);

impl PackagePaths {
    /// The folder of package `name`, if known.
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        if let Some(dir) = self.0.get(name) {
            return Some(dir.clone());
        }
        let ros = std::env::var_os("ROS_PACKAGE_PATH")?;
        std::env::split_paths(&ros).find_map(|root| {
            if root.file_name().is_some_and(|n| n == name) && root.is_dir() {
                Some(root)
            } else {
                let inside = root.join(name);
                inside.is_dir().then_some(inside)
            }
        })
    }
}

/// The folder of package `name` found from the URDF's folder `urdf_dir` where no package path
/// names it: that folder or one above it called `name`, or a folder `name` inside one of them (a
/// package unpacked with its descriptions, as pybullet_data and example-robot-data ship them,
/// and as pybullet and yourdfpy find it).
fn beside_or_above(urdf_dir: &Path, name: &str) -> Option<PathBuf> {
    let start = std::path::absolute(urdf_dir).ok()?;
    start.ancestors().find_map(|dir| {
        if dir.file_name().is_some_and(|n| n == name) {
            Some(dir.to_path_buf())
        } else {
            let inside = dir.join(name);
            inside.is_dir().then_some(inside)
        }
    })
}

/// Resolves a URDF mesh `uri` for the URDF in folder `urdf_dir`: `package://NAME/…` through
/// `packages` (then `ROS_PACKAGE_PATH`, then a folder NAME beside or above the URDF). `package:///NAME/…`, with an
/// empty authority (example-robot-data's `talos_full_v2.urdf` ships so), is read as
/// `package://NAME/…`, as Pinocchio reads it; `file://` with a relative path (Gazebo-style models
/// ship `file://meshes/…`) and a bare relative path are relative to `urdf_dir`, as Gazebo and
/// Pinocchio resolve them.
pub fn resolve(uri: &str, urdf_dir: &Path, packages: &PackagePaths) -> Result<PathBuf, String> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let rest = rest.trim_start_matches('/');
        let (name, inner) = rest.split_once('/').unwrap_or((rest, ""));
        let dir = packages
            .find(name)
            .or_else(|| beside_or_above(urdf_dir, name))
            .ok_or_else(|| {
                format!(
                    "mesh '{uri}': unknown package '{name}' (give --package-path {name}=DIR, scene.package_paths or ROS_PACKAGE_PATH)"
                )
            })?;
        return Ok(dir.join(inner));
    }
    let uri = uri.strip_prefix("file://").unwrap_or(uri);
    if uri.contains("://") {
        return Err(format!(
            "mesh '{uri}': only package://, file:// and file paths are supported"
        ));
    }
    let path = Path::new(uri);
    Ok(if path.is_absolute() {
        path.to_path_buf()
    } else {
        urdf_dir.join(path)
    })
}

/// Largest number of vertices a mesh may have.
const MAX_VERTICES: usize = 2_000_000;
/// Largest mesh file read, 512 MiB (the largest mesh of example-robot-data's robots is a few
/// MB): the reader holds the whole file and its parse in memory.
pub const MAX_MESH_BYTES: u64 = 512 << 20;

/// The bytes of `path` with its header blanked, if it is a binary STL whose 80-byte header starts
/// with `solid` (as some exporters write it, e.g. PAL's Tiago Pro gripper meshes): mesh-loader
/// takes such a file for ASCII STL and fails on its first triangle. A file is binary when its
/// size is exactly 84 bytes plus 50 per triangle its header counts. Only the first 84 bytes are
/// read unless the file is one.
fn binary_stl_headed_solid(path: &Path) -> Option<Vec<u8>> {
    use std::io::Read;
    let is_stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if !is_stl {
        return None;
    }
    let mut file = std::fs::File::open(path).ok()?;
    let mut head = [0u8; 84];
    file.read_exact(&mut head).ok()?;
    let count = u64::from(u32::from_le_bytes(head[80..84].try_into().ok()?));
    let headed_solid = head.trim_ascii_start().starts_with(b"solid");
    if !headed_solid || file.metadata().ok()?.len() != 84 + 50 * count {
        return None;
    }
    let mut bytes = head.to_vec();
    file.read_to_end(&mut bytes).ok()?;
    bytes[..80].fill(0);
    Some(bytes)
}

/// Loads the mesh file at `path` (STL, OBJ, COLLADA or glTF, by extension) as one triangle mesh scaled
/// by `scale`, with its convex hull (empty when the mesh spans less than [`MIN_HULL_VOLUME`]:
/// such a mesh can be drawn but not collide).
pub fn load(path: &Path, scale: [f64; 3]) -> Result<MeshData, String> {
    let shown = path.display();
    if !path.is_file() {
        return Err(format!("mesh file {shown} does not exist"));
    }
    let bytes = std::fs::metadata(path)
        .map_err(|e| format!("mesh {shown} cannot be read: {e}"))?
        .len();
    if bytes > MAX_MESH_BYTES {
        return Err(format!(
            "mesh {shown} is {bytes} bytes, more than the {MAX_MESH_BYTES} bytes nac-sim reads"
        ));
    }
    if !scale
        .iter()
        .all(|s| s.is_finite() && *s != 0.0 && s.abs() < 1e6)
    {
        return Err(format!(
            "mesh {shown}: scale {scale:?} must be finite and non-zero"
        ));
    }
    let parts = read_parts(path)?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (mesh_vertices, faces) in &parts {
        let base = vertices.len() as u32;
        for v in mesh_vertices {
            let p = [
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            ];
            if !p.iter().all(|x| x.is_finite()) {
                return Err(format!("mesh {shown} has a non-finite vertex"));
            }
            vertices.push(p);
        }
        for f in faces {
            if f.iter().any(|i| *i as usize >= mesh_vertices.len()) {
                return Err(format!(
                    "mesh {shown} has a face with a vertex index out of range"
                ));
            }
            triangles.push([base + f[0], base + f[1], base + f[2]]);
        }
    }
    if vertices.is_empty() || triangles.is_empty() {
        return Err(format!("mesh {shown} is empty (no triangles)"));
    }
    if vertices.len() > MAX_VERTICES {
        return Err(format!(
            "mesh {shown} has {} vertices, more than {MAX_VERTICES}",
            vertices.len()
        ));
    }
    let (hull, volume) = convex_hull(&vertices);
    let hull = if volume >= MIN_HULL_VOLUME {
        hull
    } else {
        Vec::new()
    };
    Ok(MeshData::new(path.to_path_buf(), vertices, triangles, hull))
}

/// The meshes of the file at `path`, each as vertices (in the file's units) and triangles.
fn read_parts(path: &Path) -> Result<Vec<crate::sim::gltf_mesh::Triangles>, String> {
    let shown = path.display();
    let malformed = |panic| format!("mesh {shown} is malformed (the mesh reader failed: {panic})");
    if crate::sim::gltf_mesh::is_gltf(path) {
        return crate::panic_guard::catch_quietly(|| crate::sim::gltf_mesh::read(path))
            .map_err(malformed)?
            .map_err(|e| format!("mesh {shown} {e}"));
    }
    let binary_stl = binary_stl_headed_solid(path);
    let scene = crate::panic_guard::catch_quietly(|| {
        let loader = mesh_loader::Loader::default().merge_meshes(true);
        match &binary_stl {
            Some(bytes) => loader.load_stl_from_slice(bytes, path),
            None => loader.load(path),
        }
    })
    .map_err(malformed)?
    .map_err(|e| format!("mesh {shown} cannot be read: {e}"))?;
    Ok(scene
        .meshes
        .into_iter()
        .map(|m| (m.vertices, m.faces))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A binary STL of `count` copies of a tetrahedron's four faces' worth of triangles, its
    /// header `header` padded with spaces.
    fn binary_stl(header: &[u8], count: u32) -> Vec<u8> {
        let v = [
            [0.0f32, 0.0, 0.0],
            [0.1, 0.0, 0.0],
            [0.0, 0.1, 0.0],
            [0.0, 0.0, 0.1],
        ];
        let faces = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        let mut bytes = header.to_vec();
        bytes.resize(80, b' ');
        bytes.extend_from_slice(&count.to_le_bytes());
        for t in 0..count as usize {
            bytes.extend_from_slice(&[0u8; 12]);
            for &i in &faces[t % 4] {
                for x in v[i] {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
            bytes.extend_from_slice(&[0u8; 2]);
        }
        bytes
    }

    #[test]
    fn package_uris_resolve_with_or_without_an_authority() {
        let packages = PackagePaths(BTreeMap::from([(
            "example-robot-data".to_string(),
            PathBuf::from("/data/erd"),
        )]));
        let here = Path::new("/urdf");
        for uri in [
            "package://example-robot-data/robots/m.stl",
            // talos_full_v2.urdf's form: an empty authority before the package's name.
            "package:///example-robot-data/robots/m.stl",
        ] {
            assert_eq!(
                resolve(uri, here, &packages),
                Ok(PathBuf::from("/data/erd/robots/m.stl")),
                "{uri}"
            );
        }
        let err = resolve("package:///other/m.stl", here, &packages).unwrap_err();
        assert!(err.contains("unknown package 'other'"), "{err}");
    }

    #[test]
    fn file_uris_are_absolute_or_relative_to_the_urdf() {
        let packages = PackagePaths::default();
        let here = Path::new("/models/arm");
        for (uri, path) in [
            ("file:///abs/m.stl", "/abs/m.stl"),
            ("file://meshes/m.stl", "/models/arm/meshes/m.stl"),
            ("meshes/m.stl", "/models/arm/meshes/m.stl"),
            ("/abs/m.stl", "/abs/m.stl"),
        ] {
            assert_eq!(
                resolve(uri, here, &packages),
                Ok(PathBuf::from(path)),
                "{uri}"
            );
        }
    }

    #[test]
    fn a_binary_stl_whose_header_says_solid_loads_as_binary() {
        let dir = tempfile::tempdir().unwrap();
        // 3372 triangles: the count's bytes (",\r") end the header's "line" as in PAL's Tiago
        // Pro gripper meshes, which mesh-loader alone reads as broken ASCII STL.
        let path = dir.path().join("part.stl");
        std::fs::write(&path, binary_stl(b"solid Gripper Tiago Pro", 3372)).unwrap();
        let mesh = load(&path, [1.0; 3]).unwrap();
        assert_eq!(mesh.triangles.len(), 3372);
        assert!((mesh.bounding_radius() - 0.1).abs() < 0.05);
        // An ordinary binary STL is untouched by the rule.
        std::fs::write(&path, binary_stl(b"exported", 8)).unwrap();
        assert_eq!(load(&path, [1.0; 3]).unwrap().triangles.len(), 8);
    }
}
