//! Output files are written under a temporary name and renamed when complete, so an interrupted
//! run never leaves a truncated file behind.

use std::io::Write;
use std::path::{Path, PathBuf};

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

pub fn ensure_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: cannot create output directory: {e}", dir.display()))
}

pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<PathBuf, String> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    f.finish()
}

/// A file being written; `finish` renames it into place, dropping it unfinished removes it.
pub struct AtomicFile {
    tmp: PathBuf,
    dest: PathBuf,
    out: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    pub fn create(dest: &Path) -> Result<AtomicFile, String> {
        let tmp = temp_name(dest);
        let f = std::fs::File::create(&tmp)
            .map_err(|e| format!("{}: cannot write: {e}", dest.display()))?;
        Ok(AtomicFile {
            tmp,
            dest: dest.to_path_buf(),
            out: Some(std::io::BufWriter::with_capacity(1 << 16, f)),
        })
    }

    pub fn finish(mut self) -> Result<PathBuf, String> {
        let out = self.out.take().expect("open");
        let f = out
            .into_inner()
            .map_err(|e| format!("{}: {e}", self.dest.display()))?;
        f.sync_all().ok();
        std::fs::rename(&self.tmp, &self.dest)
            .map_err(|e| format!("{}: cannot rename into place: {e}", self.dest.display()))?;
        Ok(self.dest.clone())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.as_mut().expect("open").write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().expect("open").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.is_some() {
            self.out = None;
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
