use std::io::Cursor;

use super::*;

/// A frame whose counts are integers in 0..=max, varied over the frame.
fn pattern(width: usize, height: usize, seed: u32, max: u32) -> Frame {
    let counts = (0..width * height)
        .map(|i| ((i as u32).wrapping_mul(2_654_435_761).wrapping_add(seed) % (max + 1)) as f32)
        .collect();
    Frame::new(width, height, counts).unwrap()
}

fn tiff_bytes(frames: &[Frame]) -> Vec<u8> {
    let mut bytes = Cursor::new(Vec::new());
    let mut writer = TiffStackWriter::new(&mut bytes, Path::new("memory.tif")).unwrap();
    for f in frames {
        writer.push(f).unwrap();
    }
    writer.finish().unwrap();
    bytes.into_inner()
}

fn png_bytes(frame: &Frame, depth: PngDepth) -> Vec<u8> {
    let mut bytes = Vec::new();
    write::encode_png(&mut bytes, frame, depth).unwrap();
    bytes
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("poroslide-stack-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_multi_page_tiff_reads_back_bit_for_bit() {
    let frames: Vec<Frame> = (0..5).map(|k| pattern(37, 23, k, 65535)).collect();
    let read = decode_bytes(&tiff_bytes(&frames), "memory.tif").unwrap();
    assert_eq!(read.len(), 5);
    for (a, b) in frames.iter().zip(&read) {
        assert_eq!(a.width(), b.width());
        let bits = |f: &Frame| f.counts().iter().map(|c| c.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b));
    }
}

#[test]
fn twelve_bit_counts_in_a_sixteen_bit_container_stay_as_they_are() {
    let frame = pattern(16, 9, 3, 4095);
    let read = decode_bytes(&tiff_bytes(std::slice::from_ref(&frame)), "x.tif").unwrap();
    assert_eq!(read[0], frame);
    assert!(read[0].counts().iter().all(|&c| c <= 4095.0));
}

#[test]
fn pngs_of_both_depths_read_back_bit_for_bit() {
    let eight = pattern(20, 11, 1, 255);
    let sixteen = pattern(20, 11, 2, 65535);
    assert_eq!(
        decode_bytes(&png_bytes(&eight, PngDepth::Eight), "a.png").unwrap(),
        vec![eight]
    );
    assert_eq!(
        decode_bytes(&png_bytes(&sixteen, PngDepth::Sixteen), "b.png").unwrap(),
        vec![sixteen]
    );
}

#[test]
fn the_writers_round_and_clip_like_a_camera() {
    let frame = Frame::new(4, 1, vec![-3.0, 2.4, 2.6, 70_000.0]).unwrap();
    let read = decode_bytes(&tiff_bytes(std::slice::from_ref(&frame)), "x.tif").unwrap();
    assert_eq!(read[0].counts(), &[0.0, 2.0, 3.0, 65535.0]);
    let read = decode_bytes(&png_bytes(&frame, PngDepth::Eight), "x.png").unwrap();
    assert_eq!(read[0].counts(), &[0.0, 2.0, 3.0, 255.0]);
}

#[test]
fn eight_bit_tiffs_are_read() {
    let mut bytes = Cursor::new(Vec::new());
    let mut encoder = tiff::encoder::TiffEncoder::new(&mut bytes).unwrap();
    let data: Vec<u8> = (0..12).collect();
    encoder
        .write_image::<tiff::encoder::colortype::Gray8>(4, 3, &data)
        .unwrap();
    let read = decode_bytes(bytes.get_ref(), "g8.tif").unwrap();
    assert_eq!(read[0].get(3, 2), Some(11.0));
}

#[test]
fn a_folder_is_read_in_natural_order_and_counted() {
    let dir = temp_dir("natural");
    for k in [10usize, 2, 1] {
        let frame = Frame::new(2, 2, vec![k as f32; 4]).unwrap();
        write_png(dir.join(format!("frame_{k}.png")), &frame, PngDepth::Eight).unwrap();
    }
    std::fs::write(dir.join("notes.txt"), "not an image").unwrap();
    let stack = Stack::open(&dir).unwrap();
    assert_eq!(stack.frame_count().unwrap(), 3);
    let firsts: Vec<f32> = stack.frames().map(|f| f.unwrap().counts()[0]).collect();
    assert_eq!(firsts, vec![1.0, 2.0, 10.0]);
    // the same files through a glob
    let pattern = dir.join("frame_*.png");
    let stack = Stack::open(&pattern).unwrap();
    assert_eq!(stack.files().len(), 3);
    assert!(stack.files()[2].ends_with("frame_10.png"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn natural_order_compares_numbers_by_value() {
    let mut names = vec!["f10", "f2", "f1", "f02", "g1", "f"];
    names.sort_by(|a, b| natural_order(a, b));
    assert_eq!(names, vec!["f", "f1", "f2", "f02", "f10", "g1"]);
    // digit runs longer than any integer type
    assert_eq!(
        natural_order("x123456789012345678901234567890", "x99"),
        Ordering::Greater
    );
}

#[test]
fn a_multi_page_tiff_file_is_counted_and_streamed() {
    let dir = temp_dir("pages");
    let frames: Vec<Frame> = (0..4).map(|k| pattern(8, 6, k, 4095)).collect();
    let path = dir.join("stack.tif");
    assert_eq!(write_tiff_stack(&path, &frames).unwrap(), 4);
    let stack = Stack::open(&path).unwrap();
    assert_eq!(stack.frame_count().unwrap(), 4);
    let read: Vec<Frame> = stack.frames().collect::<Result<_, _>>().unwrap();
    assert_eq!(read, frames);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_truncated_tiff_names_the_file_and_frame() {
    let frames: Vec<Frame> = (0..3).map(|k| pattern(30, 30, k, 65535)).collect();
    let bytes = tiff_bytes(&frames);
    // cut inside the last page's pixels: the first pages still decode
    let mut seen_error = false;
    for cut in [bytes.len() - 20, bytes.len() / 2, 12, 5] {
        let result = decode_bytes(&bytes[..cut], "cut.tif");
        let e = result.expect_err("a truncated file is an error");
        let message = e.to_string();
        assert!(message.starts_with("cut.tif"), "{message}");
        assert!(matches!(e, StackError::Corrupt { .. }), "{e:?}");
        seen_error = true;
    }
    assert!(seen_error);
    let e = decode_bytes(&bytes[..bytes.len() - 20], "cut.tif").unwrap_err();
    assert!(e.to_string().contains("frame"), "{e}");
}

#[test]
fn a_truncated_png_is_an_error() {
    let bytes = png_bytes(&pattern(40, 40, 0, 255), PngDepth::Eight);
    let e = decode_bytes(&bytes[..bytes.len() / 2], "cut.png").unwrap_err();
    assert!(matches!(e, StackError::Corrupt { frame: 0, .. }), "{e:?}");
    assert!(e.to_string().contains("cut.png"));
}

#[test]
fn colour_and_float_images_are_refused_with_advice() {
    let mut bytes = Cursor::new(Vec::new());
    tiff::encoder::TiffEncoder::new(&mut bytes)
        .unwrap()
        .write_image::<tiff::encoder::colortype::RGB8>(2, 2, &[0u8; 12])
        .unwrap();
    let e = decode_bytes(bytes.get_ref(), "rgb.tif").unwrap_err();
    assert!(matches!(e, StackError::Unsupported { .. }), "{e:?}");
    assert!(e
        .to_string()
        .contains("convert the images to 8- or 16-bit grey"));

    let mut bytes = Cursor::new(Vec::new());
    tiff::encoder::TiffEncoder::new(&mut bytes)
        .unwrap()
        .write_image::<tiff::encoder::colortype::Gray32Float>(2, 2, &[0.5f32; 4])
        .unwrap();
    let e = decode_bytes(bytes.get_ref(), "float.tif").unwrap_err();
    assert!(matches!(e, StackError::Unsupported { .. }), "{e:?}");

    let mut rgb_png = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut rgb_png, 2, 2);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut w = encoder.write_header().unwrap();
        w.write_image_data(&[0u8; 12]).unwrap();
    }
    let e = decode_bytes(&rgb_png, "rgb.png").unwrap_err();
    assert!(matches!(e, StackError::Unsupported { .. }), "{e:?}");
    assert!(e.to_string().contains("rgb.png, frame 0"));
}

#[test]
fn a_file_that_is_no_image_is_named() {
    let e = decode_bytes(b"t_s,a_m\n0,1\n", "data.csv").unwrap_err();
    assert!(matches!(e, StackError::NotAnImage { .. }));
    assert!(decode_bytes(b"", "empty.tif").is_err());
}

#[test]
fn frames_of_different_sizes_are_refused_at_the_first_odd_one() {
    let dir = temp_dir("sizes");
    write_png(dir.join("a1.png"), &pattern(4, 4, 0, 255), PngDepth::Eight).unwrap();
    write_png(dir.join("a2.png"), &pattern(4, 4, 1, 255), PngDepth::Eight).unwrap();
    write_png(dir.join("a3.png"), &pattern(5, 4, 2, 255), PngDepth::Eight).unwrap();
    let results: Vec<_> = Stack::open(&dir).unwrap().frames().collect();
    assert_eq!(results.len(), 3, "the iterator ends after the error");
    match &results[2] {
        Err(StackError::SizeMismatch {
            path,
            frame: 2,
            width: 5,
            expected_width: 4,
            ..
        }) => assert!(path.ends_with("a3.png")),
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_paths_empty_folders_and_unmatched_globs_are_told_apart() {
    let dir = temp_dir("missing");
    assert!(matches!(
        Stack::open(dir.join("nope.tif")),
        Err(StackError::Missing { .. })
    ));
    assert!(matches!(Stack::open(&dir), Err(StackError::Empty { .. })));
    let e = Stack::open(dir.join("img_*.tif")).unwrap_err();
    assert!(matches!(e, StackError::NoMatch { .. }), "{e:?}");
    assert!(e.to_string().contains("img_*.tif"));
    assert!(matches!(
        Stack::open(dir.join("[z.tif")),
        Err(StackError::BadPattern { .. })
    ));
    // a file listed in a stack that has gone since
    let stack = Stack::from_files(vec![dir.join("gone.png")]);
    let e = stack.frames().next().unwrap().unwrap_err();
    assert!(matches!(e, StackError::Missing { .. }));
    assert!(matches!(
        write_tiff_stack(dir.join("empty.tif"), std::iter::empty()),
        Err(StackError::NothingToWrite { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_header_claiming_a_huge_image_is_refused_before_allocating() {
    // a valid 1 x 1 PNG whose header is rewritten to 100000 x 100000 (its CRC too)
    let mut bytes = png_bytes(&pattern(1, 1, 0, 255), PngDepth::Eight);
    bytes[16..20].copy_from_slice(&100_000u32.to_be_bytes());
    bytes[20..24].copy_from_slice(&100_000u32.to_be_bytes());
    let crc = crc32(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    let e = decode_bytes(&bytes, "huge.png").unwrap_err();
    assert!(matches!(e, StackError::TooLarge { .. }), "{e:?}");
}

/// The PNG chunk checksum (CRC-32, ISO 3309), bit by bit.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn dark_and_flat_frames_correct_offset_and_gain() {
    let dark = Frame::new(2, 1, vec![100.0, 100.0]).unwrap();
    let flat = Frame::new(2, 1, vec![1100.0, 2100.0]).unwrap();
    let raw = Frame::new(2, 1, vec![600.0, 1100.0]).unwrap();
    let p = Path::new("x.tif");
    let c = Correction::new(Some((&dark, p)), Some((&flat, p)))
        .unwrap()
        .unwrap();
    // (raw - dark) * mean(flat - dark) / (flat - dark), mean = 1500
    let out = c.apply(raw, p, 0).unwrap();
    assert_eq!(out.counts(), &[750.0, 750.0]);
    let bad_flat = Frame::new(2, 1, vec![100.0, 2100.0]).unwrap();
    assert!(matches!(
        Correction::new(Some((&dark, p)), Some((&bad_flat, p))),
        Err(StackError::FlatNotAboveDark { column: 0, .. })
    ));
    let small = Frame::new(1, 1, vec![1.0]).unwrap();
    assert!(matches!(
        c.apply(small, p, 3),
        Err(StackError::SizeMismatch { frame: 3, .. })
    ));
    assert_eq!(Correction::new(None, None).unwrap(), None);
}

#[test]
fn a_dark_stack_is_averaged() {
    let dir = temp_dir("dark");
    let path = dir.join("dark.tif");
    let frames = [
        Frame::new(1, 1, vec![10.0]).unwrap(),
        Frame::new(1, 1, vec![20.0]).unwrap(),
    ];
    write_tiff_stack(&path, &frames).unwrap();
    let c = Correction::open(Some(&path), None).unwrap().unwrap();
    let out = c
        .apply(Frame::new(1, 1, vec![100.0]).unwrap(), &path, 0)
        .unwrap();
    assert_eq!(out.counts(), &[85.0]);
    std::fs::remove_dir_all(&dir).unwrap();
}
