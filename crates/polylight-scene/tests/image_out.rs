//! Writing images: every write error is returned (none is dropped with a buffered writer's
//! last flush), and a failed write leaves what stood at the path in place.

use polylight_scene::image_out::{ImageOutError, write_image, write_rgb8_png};
use polylight_scene::{HdrImage, image_in};

fn image() -> HdrImage {
    HdrImage { width: 64, height: 36, pixels: (0..64 * 36).map(|i| [i as f32 / 2304.0, 0.5, 1.0]).collect() }
}

/// `/dev/full` accepts the open and fails every write with ENOSPC: a link to it stands for a
/// full disk. Both formats report it, and the link is still there afterwards.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_an_error_and_the_link_stays() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["full.png", "full.exr"] {
        let path = dir.path().join(name);
        std::os::unix::fs::symlink("/dev/full", &path).unwrap();
        let err = write_image(&path, &image(), 0.0).expect_err(name);
        assert!(matches!(err, ImageOutError::Io { .. }), "{name}: {err:?}");
        assert!(err.to_string().contains(name), "{err}");
        assert!(path.symlink_metadata().unwrap().file_type().is_symlink(), "{name}: the link was removed");
    }
}

#[test]
fn a_missing_directory_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["no/such/dir/a.png", "no/such/dir/a.exr"] {
        let err = write_image(&dir.path().join(name), &image(), 0.0).expect_err(name);
        assert!(err.to_string().contains(name), "{err}");
    }
}

/// What is written reads back: the EXR bit for bit, the PNG at its size.
#[test]
fn written_images_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("a.exr");
    write_image(&exr, &image(), 0.0).unwrap();
    let read = image_in::read_linear_image(&exr).unwrap();
    assert_eq!(read.rgb, image().pixels.iter().map(|p| p.map(f64::from)).collect::<Vec<_>>());
    let png = dir.path().join("a.png");
    write_image(&png, &image(), 0.0).unwrap();
    assert_eq!(image::image_dimensions(&png).unwrap(), (64, 36));
}

#[test]
fn rgb_bytes_of_the_wrong_length_are_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let err = write_rgb8_png(&dir.path().join("a.png"), &[0; 10], 2, 2).expect_err("10 bytes for 2x2");
    assert!(matches!(err, ImageOutError::Png { .. }), "{err:?}");
}

/// A few hundred bytes of PNG can claim a huge image: the header's size is checked before
/// anything is decoded, against the image limits and the (smaller) light-texture limits.
#[test]
fn images_beyond_the_limits_are_refused_from_the_header() {
    use polylight_scene::image_in::{MAX_IMAGE_SIDE, MAX_TEXTURE_SIDE, read_linear_image, read_texture_image};
    let dir = tempfile::tempdir().unwrap();
    // A valid PNG header (IHDR: 1-bit grey) with one empty IDAT: the size is all it claims.
    let write = |name: &str, w: u32, h: u32| {
        let chunk = |kind: &[u8], data: &[u8]| {
            let body = [kind, data].concat();
            [&(data.len() as u32).to_be_bytes()[..], &body, &crc32fast::hash(&body).to_be_bytes()].concat()
        };
        let ihdr = [&w.to_be_bytes()[..], &h.to_be_bytes(), &[1, 0, 0, 0, 0]].concat();
        let bytes =
            [&b"\x89PNG\r\n\x1a\n"[..], &chunk(b"IHDR", &ihdr), &chunk(b"IDAT", &[]), &chunk(b"IEND", &[])].concat();
        let path = dir.path().join(name);
        std::fs::write(&path, &bytes).unwrap();
        (path, bytes.len())
    };
    let (huge, bytes) = write("huge.png", 16_000, 16_000);
    assert!(bytes < 100_000, "{bytes} bytes");
    let err = read_linear_image(&huge).expect_err("256 M pixels").to_string();
    assert!(err.contains("16000x16000") && err.contains("larger than an image may be"), "{err}");
    let (wide, _) = write("wide.png", MAX_IMAGE_SIDE as u32 + 1, 1);
    assert!(read_linear_image(&wide).is_err());
    let (texture, _) = write("texture.png", MAX_TEXTURE_SIDE as u32 + 1, 8);
    let err = read_linear_image(&texture).expect_err("no pixel data").to_string();
    assert!(err.contains("not a readable PNG"), "an image may be that wide, then its data is missing: {err}");
    let err = read_texture_image(&texture).expect_err("too wide for a texture").to_string();
    assert!(err.contains("larger than a light texture may be"), "{err}");
}

/// A pipe or a directory is refused before reading (a FIFO would block the reader forever).
#[cfg(unix)]
#[test]
fn only_regular_files_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let err = polylight_scene::image_in::read_linear_image(dir.path()).expect_err("a directory").to_string();
    assert!(err.contains("not a regular file"), "{err}");
    let fifo = dir.path().join("fifo.png");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
    if made {
        let err = polylight_scene::image_in::read_texture_image(&fifo).expect_err("a FIFO").to_string();
        assert!(err.contains("not a regular file"), "{err}");
    }
}

/// No image file holds inf or NaN: writing one is an error naming the pixel, and no file is
/// left behind.
#[test]
fn non_finite_pixels_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let mut bad = image();
    bad.pixels[3 + 64] = [1.0, f32::INFINITY, 0.0];
    for name in ["inf.png", "inf.exr"] {
        let path = dir.path().join(name);
        let err = write_image(&path, &bad, 0.0).expect_err(name);
        assert!(matches!(err, ImageOutError::NotFinite { x: 3, y: 1, .. }), "{err:?}");
        assert!(err.to_string().contains("pixel (3, 1)"), "{err}");
        assert!(!path.exists(), "{name} was written");
    }
}
