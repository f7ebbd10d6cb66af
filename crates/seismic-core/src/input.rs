//! Reading the files a run is given (scenarios, records, peer JSON, shard tables): regular files
//! only, never more than a stated number of bytes, so a FIFO cannot block a run and `/dev/zero`
//! cannot exhaust memory.

use std::io::Read;
use std::path::Path;

/// Largest input file read, bytes (about 20 million samples of text): a larger file is refused,
/// and the limit holds while reading, whatever the file system says about the size.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The bytes of `path`, refused (with a message for the user) when it is not a regular file or
/// holds more than `limit` bytes.
pub fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if !meta.is_file() {
        return Err(format!("is not a regular file ({}): give a file", file_type_name(&meta)));
    }
    if meta.len() > limit {
        return Err(too_large(meta.len(), limit));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64, limit));
    }
    Ok(bytes)
}

/// The text of `path` (UTF-8, byte-order mark kept), with the checks of [`read_limited`].
pub fn read_text(path: &Path, limit: u64) -> Result<String, String> {
    String::from_utf8(read_limited(path, limit)?).map_err(|_| "is not a text file (not valid UTF-8)".to_string())
}

fn too_large(bytes: u64, limit: u64) -> String {
    format!("the file is {} MiB or more, above the {} MiB limit for an input file", bytes >> 20, limit >> 20)
}

fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}
