//! A scene's report in a real browser: headless Chromium opens the page from disk.

use super::*;

/// The Chromium the tests drive (scripts/ensure-chromium installs it).
fn chromium() -> std::process::Command {
    let exe = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|c| {
            std::process::Command::new(c)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .expect("no chromium: the report's browser test needs it (scripts/ensure-chromium)");
    let profile = std::env::temp_dir().join(format!(
        "pbrcheck-chromium-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let mut c = std::process::Command::new(exe);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
        "--virtual-time-budget=4000",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

#[test]
fn the_scene_report_works_in_a_real_browser() {
    // a scene's folder, opened from disk in headless Chromium: no console error, every image
    // decodes, each viewer mode sets its layers apart, and the pictures of the slider at two
    // places and of the toggle in its two phases differ (GPU against the truth, whose noise at
    // 16 samples shows in every preview). The screenshots stay in reports/browser/.
    let dir = std::env::temp_dir().join(format!("pbrcheck-browser-{}", std::process::id()));
    let scene = at_size(shipped_scene("area_sphere.toml"), 96, 48);
    let r = render(common::gpu(), &Source::shipped(), &scene, 16, &|_| {}).unwrap();
    harness::scene::output::write(&dir, &scene, &r, "test", "").unwrap();
    let url = format!("file://{}", dir.join("index.html").display());
    let out = chromium()
        .arg("--dump-dom")
        .arg(format!("{url}#selftest&still"))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    for line in log.lines().filter(|l| l.contains(":CONSOLE")) {
        assert!(
            !(line.contains("Uncaught") || line.contains("Error")),
            "console: {line}"
        );
    }
    let json = dom
        .split("<pre id=\"selftest\">")
        .nth(1)
        .and_then(|s| s.split("</pre>").next())
        .unwrap_or_else(|| panic!("the self-test did not run: {dom}"));
    let result: serde_json::Value = serde_json::from_str(&json.replace("&amp;", "&")).unwrap();
    assert_eq!(result["errors"], serde_json::json!([]), "{result}");
    assert_eq!(result["undecoded"], serde_json::json!([]), "{result}");
    assert_eq!(result["modes"], 5, "{result}");
    assert!(
        result["readout"].as_str().unwrap().contains("pixel"),
        "{result}"
    );
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/browser");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = |name: &str, view: &str| {
        let file = shots.join(format!("{name}.png"));
        let out = chromium()
            .arg(format!("--screenshot={}", file.display()))
            .arg("--window-size=480,320")
            .arg(format!("{url}#{view}&a=gpu&b=truth&still&only"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read(&file).unwrap()
    };
    let swipe = [
        shot("swipe-20", "mode=swipe&split=0.2"),
        shot("swipe-80", "mode=swipe&split=0.8"),
    ];
    let flicker = [
        shot("flicker-a", "mode=flicker&phase=0"),
        shot("flicker-b", "mode=flicker&phase=1"),
    ];
    let blend = shot("blend", "mode=blend&split=0.5");
    let difference = shot("difference", "mode=difference");
    let two_up = shot("two-up", "mode=two-up");
    // the same view twice is the same file: a difference below is the picture's
    assert_eq!(shot("flicker-a-again", "mode=flicker&phase=0"), flicker[0]);
    assert_ne!(swipe[0], swipe[1], "the slider does not move the split");
    assert_ne!(
        flicker[0], flicker[1],
        "the toggle does not change the picture"
    );
    for (name, s) in [
        ("blend", &blend),
        ("difference", &difference),
        ("two-up", &two_up),
    ] {
        assert_ne!(s, &flicker[0], "{name} shows the same picture as A alone");
        assert_ne!(s, &flicker[1], "{name} shows the same picture as B alone");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
