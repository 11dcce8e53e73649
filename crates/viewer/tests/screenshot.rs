//! `mlsslice-view --screenshot` under Xvfb with Mesa's software OpenGL: the real window,
//! the real GPU renderer. Skips (with a message) when Xvfb is not installed; `.ci/run`
//! installs it.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a free display, killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn which(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn start_xvfb() -> Option<Xvfb> {
    let Some(xvfb) = which("Xvfb") else {
        eprintln!(
            "SKIPPED: Xvfb is not installed (apt-get install xvfb libgl1-mesa-dri); .ci/run installs it"
        );
        return None;
    };
    // A display number unlikely to be taken: different per process and, through the
    // counter, per test within it (the tests of this file run in parallel threads).
    static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let base = 200 + (std::process::id() % 500) * 4;
    for n in (0..20).map(|_| base + NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)) {
        if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
            || Path::new(&format!("/tmp/.X{n}-lock")).exists()
        {
            continue;
        }
        let display = format!(":{n}");
        let child = Command::new(&xvfb)
            .args([
                display.as_str(),
                "-screen",
                "0",
                "1600x1000x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .ok()?;
        let mut server = Xvfb { child, display };
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            // Ours only while it still runs: a server that lost the display to another
            // exits, and the socket it sees is the other's.
            if let Ok(Some(_)) = server.child.try_wait() {
                break; // it exited: try another display
            }
            if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                return Some(server);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        drop(server);
    }
    panic!("Xvfb is installed but would not start on any display");
}

#[allow(clippy::unwrap_used)] // a test helper: a bad PNG fails the test
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Runs the viewer on the display with `args` and `--screenshot png`; panics with its
/// stderr unless it succeeds.
#[allow(clippy::unwrap_used)] // a test helper: a failure fails the test
fn screenshot(x: &Xvfb, args: &[&str], png: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_mlsslice-view"))
        .args(args)
        .arg("--screenshot")
        .arg(png)
        .env("DISPLAY", &x.display)
        .env("LIBGL_ALWAYS_SOFTWARE", "1")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "status {:?}\nstderr:\n{stderr}",
        out.status
    );
}

#[test]
fn screenshot_of_a_sliced_shape_under_xvfb() {
    let Some(x) = start_xvfb() else { return };
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("shot.png");
    screenshot(&x, &["synth:wine-glass:20000", "--size", "1000x700"], &png);
    let (w, h, rgba) = read_png(&png);
    assert_eq!((w, h), (1000, 700));

    // Not blank: many distinct colours.
    let mut colours: Vec<[u8; 3]> = rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 200, "{} distinct colours", colours.len());

    // The 3D view (left half of the central panel) shows the GPU-drawn points: its
    // background is the renderer's clear colour (20, 20, 26) and many of its pixels are
    // colours of the height map, which nothing else draws.
    std::fs::copy(
        &png,
        std::env::temp_dir().join("mlsslice-view-test-shot.png"),
    )
    .ok();
    let px = |x: u32, y: u32| {
        let i = 4 * (y * w + x) as usize;
        [rgba[i], rgba[i + 1], rgba[i + 2]]
    };
    let viridis = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = px(x, y).map(u16::from);
            // Green-dominant or purple-blue: viridis hues; egui's greys have r ≈ g ≈ b.
            (g > r + 30 && g > 90) || (b > r + 40 && b > g + 40)
        })
        .count();
    assert!(viridis > 2000, "{viridis} point-coloured pixels");
    let clear = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| px(x, y) == [20, 20, 26])
        .count();
    assert!(clear > 10_000, "{clear} pixels of the 3D view's background");
}

/// With `--process fdm` the layer view (the right half) draws the layer's toolpaths: the
/// infill's green and the inner wall's orange, which nothing else there draws.
#[test]
fn screenshot_of_fdm_toolpaths_under_xvfb() {
    let Some(x) = start_xvfb() else { return };
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("fdm.png");
    screenshot(
        &x,
        &[
            "synth:can:20000",
            "--units",
            "10",
            "--process",
            "fdm",
            "--size",
            "1200x800",
        ],
        &png,
    );
    std::fs::copy(
        &png,
        std::env::temp_dir().join("mlsslice-view-test-fdm.png"),
    )
    .ok();
    let (w, h, rgba) = read_png(&png);
    let near = |x: u32, y: u32, c: [u8; 3]| {
        let i = 4 * (y * w + x) as usize;
        (0..3).all(|k| rgba[i + k].abs_diff(c[k]) <= 25)
    };
    // The layer view: right of the 3D view, above the analysis plots.
    let count = |c: [u8; 3]| {
        (h / 8..h * 2 / 3)
            .flat_map(|y| (w * 5 / 8..w).map(move |x| (x, y)))
            .filter(|&(x, y)| near(x, y, c))
            .count()
    };
    // A legend dot is about 50 pixels; a one-pixel loop around the can's section several
    // hundred (about 250 within the colour tolerance), the infill's lines more.
    let fill = count([90, 200, 110]);
    let inner = count([250, 150, 60]);
    assert!(fill > 100, "{fill} infill pixels in the layer view");
    assert!(inner > 100, "{inner} inner-wall pixels in the layer view");
}

#[test]
fn bench_mode_reports_frame_times_under_xvfb() {
    let Some(x) = start_xvfb() else { return };
    let out = Command::new(env!("CARGO_BIN_EXE_mlsslice-view"))
        .args([
            "synth:sphere:20000",
            "--no-slice",
            "--size",
            "800x600",
            "--bench-frames",
            "10",
        ])
        .env("DISPLAY", &x.display)
        .env("LIBGL_ALWAYS_SOFTWARE", "1")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "status {:?}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("10 frames orbiting 20000 points (GPU renderer)"),
        "{stdout}"
    );
    assert!(stdout.contains("median"), "{stdout}");
}
