//! `fb`'s own tests.

use javelin::testing::fb::*;

/// The frame fills the largest 5:4 box at projector sizes, whole and centred.
#[test]
fn the_frame_fills_the_largest_box_at_projector_sizes() {
    for ((w, h), want) in [
        ((1280.0, 1024.0), (0.0, 0.0, 1280.0, 1024.0)),
        ((1280.0, 800.0), (140.0, 0.0, 1000.0, 800.0)),
        ((1024.0, 768.0), (32.0, 0.0, 960.0, 768.0)),
        ((1366.0, 768.0), (203.0, 0.0, 960.0, 768.0)),
        ((1920.0, 1080.0), (285.0, 0.0, 1350.0, 1080.0)),
        ((3840.0, 2160.0), (570.0, 0.0, 2700.0, 2160.0)),
        ((640.0, 1000.0), (0.0, 244.0, 640.0, 512.0)),
    ] {
        let (x, y, bw, bh, _) = fit_box((w, h));
        assert_eq!((x, y, bw, bh), want, "{w} x {h}");
        assert!(x + bw <= w && y + bh <= h);
    }
    assert_eq!(fit_box((1280.0, 1024.0)).4, 2.0);
    assert_eq!(start_size((16384, 16384)), (960, 768));
    assert_eq!(start_size((1280, 1024)), (960, 768));
    assert_eq!(start_size((800, 640)), (800, 640));
}

#[test]
fn a_colour_number_past_15_is_taken_modulo_16_and_never_panics() {
    let mut f = Frame::new();
    f.plot(1, 1, Colour::new(17));
    f.hline(0, 5, 2, Colour::new(255));
    f.text(10, 10, "x", Colour::new(200), 1);
    assert_eq!((f.get(1, 1), f.get(3, 2)), (colour::RED, colour::GREY));
    assert_eq!(Colour::new(255).number(), 15);
    assert!(f.pixels().iter().all(|&c| c < 16));
    let _ = f.to_rgb(Ink::BlackAndWhite, 1);
    let _ = f.to_rgba(1);
}

#[test]
fn primitives_are_clipped_and_exact() {
    let mut f = Frame::new();
    f.line(-10, -10, 600, 600, colour::WHITE);
    assert_eq!(f.get(0, 0), colour::WHITE);
    assert_eq!(f.get(100, 100), colour::WHITE);
    f.fill_rect(10, 10, 12, 11, colour::RED);
    let reds = f.pixels().iter().filter(|&&c| c == colour::RED.number()).count();
    assert_eq!(reds, 6);
    f.clear(colour::BLACK);
    f.fill_polygon(&[(10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0)], colour::GREEN);
    assert_eq!(f.pixels().iter().filter(|&&c| c == colour::GREEN.number()).count(), 100);
}

#[test]
fn flashing_colours_alternate_and_steady_ones_do_not() {
    let mut f = Frame::new();
    f.plot(0, 0, colour::FLASH);
    f.plot(1, 0, colour::GREEN);
    let (a, b) = (f.to_rgba(0), f.to_rgba(1));
    assert_eq!(&a[0..3], &[255, 255, 0]);
    assert_eq!(&b[0..3], &[0, 255, 255]);
    assert_eq!(&a[4..7], &b[4..7]);
    assert_eq!(flash_phase(0.2), 0);
    assert_eq!(flash_phase(0.7), 1);
    assert_eq!(flash_phase(1.1), 0);
}

#[test]
fn black_and_white_is_white_paper_with_black_ink() {
    let mut f = Frame::new();
    f.fill_rect(0, 0, 3, 3, colour::WHITE);
    let rgb = f.to_rgb(Ink::BlackAndWhite, 1);
    assert_eq!(&rgb[0..3], &[0, 0, 0], "white on screen is black ink");
    let far = (100 * W + 100) * 3;
    assert_eq!(&rgb[far..far + 3], &[255, 255, 255], "black screen is white paper");
    assert!(rgb.chunks(3).all(|p| p == [0, 0, 0] || p == [255, 255, 255]));
}

#[test]
fn text_uses_the_8x8_font() {
    let mut f = Frame::new();
    f.print(0, 0, "I", colour::WHITE);
    let lit = (0..8).flat_map(|y| (0..8).map(move |x| (x, y))).filter(|&(x, y)| f.get(x, y) != colour::BLACK).count();
    assert!(lit > 6 && lit < 30, "{lit}");
}
