//! The non-interactive outputs: a frame as a PNG, and the frame-time report.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context as _, Result};

/// Writes an egui image as an 8-bit RGBA PNG, atomically (temp file + rename).
///
/// # Errors
/// When the file cannot be written.
pub fn write_png(path: &Path, image: &egui::ColorImage) -> Result<()> {
    let [w, h] = image.size;
    let (w, h) = (
        u32::try_from(w).context("image too wide")?,
        u32::try_from(h).context("image too high")?,
    );
    let rgba: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(egui::Color32::to_array)
        .collect();
    mls_core::write_atomically::<anyhow::Error>(path, |out| {
        let mut enc = png::Encoder::new(out, w, h);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(&rgba)?;
        writer.finish()?;
        Ok(())
    })
    .with_context(|| format!("writing {}", path.display()))
}

/// The median, 90th percentile and mean of the intervals between frame start times.
#[must_use]
pub fn frame_stats(times: &[Instant]) -> Option<(f64, f64, f64)> {
    let mut dt: Vec<f64> = times
        .windows(2)
        .map(|w| (w[1] - w[0]).as_secs_f64() * 1e3)
        .collect();
    if dt.is_empty() {
        return None;
    }
    dt.sort_by(f64::total_cmp);
    #[allow(clippy::cast_precision_loss)] // frame counts are small
    let mean = dt.iter().sum::<f64>() / dt.len() as f64;
    let median = dt[dt.len() / 2];
    let p90 = dt[(dt.len() * 9 / 10).min(dt.len() - 1)];
    Some((median, p90, mean))
}

/// The one-line benchmark report.
#[must_use]
pub fn frame_report(times: &[Instant], points: usize, gpu: bool) -> String {
    match frame_stats(times) {
        Some((median, p90, mean)) => format!(
            "{} frames orbiting {points} points ({}): median {median:.2} ms, p90 {p90:.2} ms, \
             mean {mean:.2} ms per frame ({:.1} fps at the median)",
            times.len() - 1,
            if gpu { "GPU renderer" } else { "CPU fallback" },
            1e3 / median
        ),
        None => "no frames measured".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn stats_of_known_intervals() {
        let t0 = Instant::now();
        let ms = |m: u64| t0 + Duration::from_millis(m);
        let times = [ms(0), ms(10), ms(30), ms(40), ms(50)];
        let (median, p90, mean) = frame_stats(&times).unwrap();
        assert!((median - 10.0).abs() < 1e-9);
        assert!((p90 - 20.0).abs() < 1e-9);
        assert!((mean - 12.5).abs() < 1e-9);
        assert!(frame_stats(&times[..1]).is_none());
    }

    #[test]
    fn png_has_the_size_and_pixels() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.png");
        let mut image = egui::ColorImage::filled([3, 2], egui::Color32::RED);
        image.pixels[1] = egui::Color32::BLUE;
        write_png(&path, &image).unwrap();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (3, 2));
        assert_eq!(&buf[..8], &[255, 0, 0, 255, 0, 0, 255, 255]);
    }
}
