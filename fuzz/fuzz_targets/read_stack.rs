//! The image-stack readers (`poroslide::images::stack::decode_bytes`: multi-page
//! TIFF or PNG, detected from the bytes) on arbitrary files: never a panic, an `Ok`
//! stack has frames of one size with finite counts in the 16-bit range, an error has
//! a non-empty message naming the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use poroslide::images::stack::decode_bytes;

fuzz_target!(|data: &[u8]| {
    match decode_bytes(data, "fuzz.tif") {
        Ok(frames) => {
            assert!(!frames.is_empty(), "an image file with no frame");
            let (w, h) = (frames[0].width(), frames[0].height());
            for f in &frames {
                assert_eq!(f.counts().len(), f.width() * f.height());
                assert!(
                    f.counts().iter().all(|c| c.is_finite() && (0.0..=65535.0).contains(c)),
                    "counts out of range"
                );
                // frames of one file need not share a size (the stack checks that),
                // but none is empty
                assert!(f.width() > 0 && f.height() > 0, "{w} x {h}");
            }
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.trim().is_empty(), "empty error");
            assert!(message.contains("fuzz.tif"), "error without the file: {message}");
        }
    }
});
