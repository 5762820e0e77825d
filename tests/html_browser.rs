//! The HTML report in a real browser: headless Chromium renders the example's report, and a
//! page holding each of its plots in a cell of its own, to PNG; the screenshots must show a
//! page with text and colour, and every plot must have drawn coloured pixels.
//!
//! Chromium (`/usr/bin/chromium`, or the binary `FBS_CHROMIUM` names) is required under CI,
//! which installs it (`.ci/run`): there a missing browser fails the tests. On a machine
//! without it (a newcomer's fresh clone) they are skipped with a message on the terminal that
//! says how to install it, so that `cargo test` passes. Screenshots are left in the target
//! folder (`target/tmp/html-browser/`) for a person to look at.

mod page;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use fbs::report::{self, Format};

/// A decoded screenshot: width, height and RGB pixels.
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Shot {
    fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }

    /// Pixels of the region that are not white, and that are clearly coloured (not grey).
    fn count(&self, (x0, y0, x1, y1): (usize, usize, usize, usize)) -> (usize, usize) {
        let (mut inked, mut coloured) = (0, 0);
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                let [r, g, b] = self.pixel(x, y);
                let (hi, lo) = (r.max(g).max(b), r.min(g).min(b));
                inked += usize::from(lo < 235);
                coloured += usize::from(hi - lo > 60);
            }
        }
        (inked, coloured)
    }

    /// The lowest row with anything on it.
    fn last_row(&self) -> usize {
        (0..self.height)
            .rev()
            .find(|&y| (0..self.width).any(|x| self.pixel(x, y) != [255, 255, 255]))
            .unwrap_or(0)
    }
}

fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("FBS_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let on_path = std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>());
    ["/usr/bin/chromium".into()]
        .into_iter()
        .chain(on_path.flat_map(|dir| ["chromium", "chromium-browser"].map(|n| dir.join(n))))
        .find(|p: &PathBuf| p.is_file())
}

/// Chromium, or `None` (the test is skipped, and says so) on a machine without it outside CI.
fn browser() -> Option<PathBuf> {
    if let Some(found) = chromium() {
        return Some(found);
    }
    let install = "install it with `apt-get install -y chromium` (or point FBS_CHROMIUM at a \
                   Chrome or Chromium binary)";
    if std::env::var_os("CI").is_some() {
        panic!("the HTML browser tests need Chromium under CI: {install}");
    }
    // Straight to the terminal: the test harness captures `eprintln!` of passing tests.
    use std::io::Write as _;
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED (no Chromium): the HTML browser test; {install} to run it"
    );
    None
}

/// Renders `page` at `size` CSS px to a PNG beside it and decodes it.
fn screenshot(chromium: &Path, page: &Path, size: (u32, u32)) -> Shot {
    let png = page.with_extension("png");
    let _ = std::fs::remove_file(&png);
    let profile = tempfile::tempdir().unwrap();
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("--window-size={},{}", size.0, size.1))
        .arg(format!("file://{}", page.display()))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("chromium starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "chromium failed: {status}");
            break;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not finish within two minutes");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let file =
        std::io::BufReader::new(std::fs::File::open(&png).expect("chromium wrote the screenshot"));
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let (width, height) = (info.width as usize, info.height as usize);
    let channels = info.line_size / width;
    assert!(
        channels >= 3 && info.bit_depth == png::BitDepth::Eight,
        "{info:?}"
    );
    let rgb = buf[..info.line_size * height]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Shot { width, height, rgb }
}

fn folder() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("html-browser");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_example_report_renders_as_a_page_with_text_and_plots() {
    let Some(chromium) = browser() else { return };
    let html = report::render(&page::report("bumerang-synthetic"), Format::Html, false);
    let path = folder().join("bumerang-synthetic.html");
    std::fs::write(&path, &html).unwrap();
    let (width, height) = (1000, 24_000);
    let shot = screenshot(&chromium, &path, (width, height));
    assert_eq!((shot.width, shot.height), (width as usize, height as usize));
    let bottom = shot.last_row();
    assert!(
        bottom > 4_000,
        "the page is {bottom} px tall: something is missing"
    );
    assert!(
        bottom < shot.height - 200,
        "the page is taller than the screenshot"
    );
    let (inked, coloured) = shot.count((0, 0, shot.width, bottom));
    let area = shot.width * bottom;
    assert!(
        inked * 100 > 8 * area,
        "only {inked} of {area} pixels are drawn"
    );
    // The code cases' sheets and tables are mostly black on white: 2 % of the page in colour
    // is the plots' curves, bands and the banner.
    assert!(
        coloured * 100 > 2 * area,
        "only {coloured} coloured pixels of {area}"
    );
    // The verdict banner sits at the top: amber for inconclusive, tinted inside.
    let (banner_ink, banner_colour) = shot.count((40, 100, 960, 190));
    assert!(
        banner_ink > 10_000 && banner_colour > 2_000,
        "{banner_ink} {banner_colour}"
    );
    eprintln!("screenshot: {}", path.with_extension("png").display());
}

#[test]
fn every_plot_draws_in_the_browser() {
    let Some(chromium) = browser() else { return };
    let report = page::report("bumerang-synthetic");
    let html = report::render(&report, Format::Html, false);
    let svgs = page::svgs(&html);
    assert!(svgs.len() >= 10, "{} plots", svgs.len());
    let (cell_w, cell_h, columns) = (480, 360, 2);
    let mut grid = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><style>\
         body {{ margin: 0; background: #fff; display: grid; grid-template-columns: repeat({columns}, {cell_w}px); \
         grid-auto-rows: {cell_h}px; }} div {{ overflow: hidden; }} \
         svg {{ display: block; width: 100%; height: 100%; }}</style></head><body>"
    );
    for svg in &svgs {
        grid.push_str(&format!("<div>{svg}</div>"));
    }
    grid.push_str("</body></html>");
    let path = folder().join("plots.html");
    std::fs::write(&path, grid).unwrap();
    let rows = svgs.len().div_ceil(columns);
    let size = ((cell_w * columns) as u32, (cell_h * rows) as u32 + 40);
    let shot = screenshot(&chromium, &path, size);
    for (i, svg) in svgs.iter().enumerate() {
        let (x, y) = ((i % columns) * cell_w, (i / columns) * cell_h);
        let (inked, coloured) = shot.count((x, y, x + cell_w, y + cell_h));
        let label = page::attribute(svg, "aria-label").unwrap();
        assert!(inked > 4_000, "`{label}` drew only {inked} pixels");
        assert!(
            coloured > 100,
            "`{label}` drew only {coloured} coloured pixels"
        );
    }
    eprintln!("screenshot: {}", path.with_extension("png").display());
}
