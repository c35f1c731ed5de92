//! Any bytes, as lossy UTF-8 text, through the URDF reader (`robotc_urdf::read`). Fails on a
//! panic, on an error placed outside the text, on errors out of document order, or on a
//! failure without an error.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Err(errors) = robotc_urdf::read(&text) else { return };
    assert!(!errors.is_empty(), "a failure without an error");
    let lines: Vec<&str> = text.split('\n').collect();
    for e in &errors {
        assert!(e.pos.line >= 1 && e.pos.col >= 1, "{e:?}");
        let line = lines.get(e.pos.line as usize - 1).unwrap_or_else(|| panic!("{e:?} past the last line"));
        assert!(e.pos.col as usize <= line.chars().count() + 1, "{e:?} past the end of its line");
    }
    assert!(errors.windows(2).all(|w| w[0].pos <= w[1].pos), "errors out of document order: {errors:?}");
});
