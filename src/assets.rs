//! Where nac-sim finds the files it ships (the arm's URDF, the demonstration): a relative path is
//! looked up in the working directory, then in the nac-sim source tree.

use std::path::{Path, PathBuf};

/// `path` as given if it is absolute or exists; else under the nac-sim source tree if it exists
/// there; else as given (so that the error names what the user wrote).
pub fn resolve_asset(path: &Path) -> PathBuf {
    if path.is_absolute() || path.exists() {
        return path.to_path_buf();
    }
    let in_tree = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    if in_tree.exists() {
        in_tree
    } else {
        path.to_path_buf()
    }
}
