//! `skfacl view` and `simulate --episode/--html`: the page holds the trajectory's
//! values, a malformed or truncated input is a clear error that writes nothing,
//! and the GIF is the same bytes for the same input.

use crate::binary::{arg, assert_clean_failure, assert_success, json_file};
use std::path::Path;

/// The `skfacl-data` JSON document of a page.
fn page_data(html: &str) -> serde_json::Value {
    let start = html
        .find("<script type=\"application/json\" id=\"skfacl-data\">")
        .expect("the data element")
        + "<script type=\"application/json\" id=\"skfacl-data\">".len();
    let end = start + html[start..].find("</script>").expect("its end");
    serde_json::from_str(&html[start..end]).expect("JSON data")
}

fn decode_f64(b64: &str) -> Vec<f64> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => u32::from(c - b'A'),
        b'a'..=b'z' => u32::from(c - b'a') + 26,
        b'0'..=b'9' => u32::from(c - b'0') + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut bytes = Vec::new();
    for chunk in b64.as_bytes().chunks(4) {
        let pads = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk
            .iter()
            .map(|&c| if c == b'=' { 0 } else { value(c) })
            .fold(0u32, |acc, v| (acc << 6) | v);
        let three = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        bytes.extend_from_slice(&three[..3 - pads]);
    }
    bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
        .collect()
}

fn simulate(dir: &Path, method: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let csv = dir.join(format!("{method}.csv"));
    let episode = dir.join(format!("{method}.json"));
    let o = skfacl!(
        "simulate --preset case2 --method {} --trajectory {} --episode {}",
        method,
        arg(&csv),
        arg(&episode)
    );
    assert_success(&o);
    (csv, episode)
}

#[test]
fn the_page_embeds_the_trajectory_values_exactly() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (csv, episode) = simulate(dir.path(), "kc");
    let html = dir.path().join("view.html");
    assert_success(&skfacl!("view {} --out {}", arg(&csv), arg(&html)));
    let page = std::fs::read_to_string(&html).expect("the page");
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "a network reference"
    );
    let data = page_data(&page);
    let text = std::fs::read_to_string(&csv).expect("the CSV");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    let e = &data["episodes"][0];
    assert_eq!(e["instants"].as_u64(), Some(rows.len() as u64));
    let column = |v: &serde_json::Value| decode_f64(v.as_str().expect("base64"));
    let times = column(&e["time"]);
    let ex = column(&e["evader"]["x"]);
    let p1y = column(&e["pursuers"][1]["y"]);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(times[k].to_bits(), row[0].to_bits(), "t at {k}");
        assert_eq!(ex[k].to_bits(), row[1].to_bits(), "evader_x at {k}");
        assert_eq!(p1y[k].to_bits(), row[8].to_bits(), "p1_y at {k}");
    }
    // The episode file has the same tracks, and the per-step values.
    let json = json_file(&episode);
    assert_eq!(json["times"].as_array().map(Vec::len), Some(rows.len()));
    assert_eq!(json["evader"]["x"][3].as_f64(), Some(rows[3][1]));
    let guide = json["pursuers"][0]["guide_heading"]
        .as_array()
        .expect("guide headings");
    assert_eq!(guide.len(), rows.len() - 1);
    // Knowledge control flies its guide: the correction is zero and the heading
    // flown over step j (recorded at instant j + 1) is the guide's.
    for (j, g) in guide.iter().enumerate() {
        assert_eq!(json["pursuers"][0]["correction"][j].as_f64(), Some(0.0));
        assert_eq!(g.as_f64(), Some(rows[j + 1][6]), "step {j}");
    }
}

/// `text` with the last field of line `index` (0 = the header) removed.
fn without_last_field(text: &str, index: usize) -> String {
    text.lines()
        .enumerate()
        .map(|(i, line)| match line.rfind(',') {
            Some(comma) if i == index => format!("{}\n", &line[..comma]),
            _ => format!("{line}\n"),
        })
        .collect()
}

#[test]
fn a_truncated_or_malformed_input_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (csv, episode) = simulate(dir.path(), "kc");
    let text = std::fs::read_to_string(&csv).expect("the CSV");
    let html = dir.path().join("view.html");
    let cases = [
        // Cut in the middle of a line (as a copy that stopped short).
        ("cut.csv", text[..text.len() / 2].to_owned(), "no line end"),
        // A missing field.
        (
            "short.csv",
            without_last_field(&text, 2),
            "fields, the header has",
        ),
        (
            "word.csv",
            text.replacen("\n3,", "\n3,x", 1),
            "is not a finite number",
        ),
        (
            "header.csv",
            text.replacen("evader_x", "ex", 1),
            "the header must start with",
        ),
        ("empty.csv", String::new(), "empty file"),
    ];
    for (name, content, needle) in cases {
        let bad = dir.path().join(name);
        std::fs::write(&bad, content).expect("write");
        let o = skfacl!("view {} --out {}", arg(&bad), arg(&html));
        assert_clean_failure(&o, needle);
        assert_clean_failure(&o, name);
        assert!(!html.exists(), "{name}: a page was written");
    }
    // The line is named: line 1 is the header, line 5 holds t = 3.
    let bad = dir.path().join("word.csv");
    assert_clean_failure(
        &skfacl!("view {} --out {}", arg(&bad), arg(&html)),
        "line 5:",
    );
    // An episode file cut short: JSON's line and column.
    let json = std::fs::read_to_string(&episode).expect("the episode");
    let cut = dir.path().join("cut.json");
    std::fs::write(&cut, &json[..json.len() / 3]).expect("write");
    let o = skfacl!("view {} --out {}", arg(&cut), arg(&html));
    assert_clean_failure(&o, "cut.json: line 1, column");
    assert!(!html.exists());
    // One bad input among good ones: nothing is written either.
    let cut_csv = dir.path().join("cut.csv");
    let o = skfacl!("view {} {} --out {}", arg(&csv), arg(&cut_csv), arg(&html));
    assert_clean_failure(&o, "cut.csv");
    assert!(!html.exists());
    assert_clean_failure(
        &skfacl!("view {}", arg(&csv)),
        "--out FILE.html, --gif FILE.gif",
    );
}

#[test]
fn two_episodes_share_one_page_and_the_gif_is_deterministic() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (_, kc) = simulate(dir.path(), "kc");
    let (_, facl) = simulate(dir.path(), "facl");
    let html = dir.path().join("both.html");
    let gif = dir.path().join("both.gif");
    let gif2 = dir.path().join("again.gif");
    assert_success(&skfacl!(
        "view {} {} --out {} --gif {} --frames 8",
        arg(&kc),
        arg(&facl),
        arg(&html),
        arg(&gif)
    ));
    assert_success(&skfacl!(
        "view {} {} --gif {} --frames 8",
        arg(&kc),
        arg(&facl),
        arg(&gif2)
    ));
    let data = page_data(&std::fs::read_to_string(&html).expect("page"));
    assert_eq!(data["episodes"].as_array().map(Vec::len), Some(2));
    let bytes = std::fs::read(&gif).expect("gif");
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(bytes, std::fs::read(&gif2).expect("gif"));
}

#[test]
fn simulate_html_is_the_page_of_its_episode_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let episode = dir.path().join("kc.json");
    let html = dir.path().join("kc.html");
    let viewed = dir.path().join("viewed.html");
    assert_success(&skfacl!(
        "simulate --preset case2 --method kc --episode {} --html {}",
        arg(&episode),
        arg(&html)
    ));
    assert_success(&skfacl!(
        "view {} --out {} --title {}",
        arg(&episode),
        arg(&viewed),
        "case2,"
    ));
    let a = page_data(&std::fs::read_to_string(&html).expect("page"));
    let b = page_data(&std::fs::read_to_string(&viewed).expect("page"));
    assert_eq!(a["episodes"], b["episodes"]);
    assert!(a["episodes"][0]["capture_distance"].is_null());
    assert!(a["episodes"][0]["pursuers"][0]["guide"].is_string());
}

#[test]
fn a_results_folder_becomes_an_index_of_its_reports_figures_curves_and_runs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let results = dir.path().join("results");
    assert_success(&skfacl!(
        "reproduce --quick --episodes 40 --quiet --out {}",
        arg(&results)
    ));
    let html = dir.path().join("index.html");
    assert_success(&skfacl!("view {} --out {}", arg(&results), arg(&html)));
    let data = page_data(&std::fs::read_to_string(&html).expect("page"));
    let folder = &data["results"][0];
    let trajectories = std::fs::read_dir(results.join("trajectories"))
        .expect("trajectories")
        .count();
    assert_eq!(
        folder["episodes"].as_array().map(Vec::len),
        Some(trajectories)
    );
    let documents = folder["documents"].as_array().expect("documents");
    assert!(
        documents.iter().any(|d| d["name"] == "summary.md"
            && d["html"].as_str().is_some_and(|h| h.contains("<table>")))
    );
    let figures = folder["figures"].as_array().expect("figures");
    assert!(!figures.is_empty());
    assert!(figures.iter().all(|f| {
        f["uri"]
            .as_str()
            .is_some_and(|u| u.starts_with("data:image/png;base64,"))
    }));
    assert!(!folder["curves"].as_array().expect("curves").is_empty());
    // A GIF animates episodes, not folders; a folder of nothing is no results folder.
    let gif = dir.path().join("folder.gif");
    assert_clean_failure(
        &skfacl!("view {} --gif {}", arg(&results), arg(&gif)),
        "not results folders",
    );
    assert!(!gif.exists());
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("mkdir");
    assert_clean_failure(
        &skfacl!("view {} --out {}", arg(&empty), arg(&html)),
        "not a results folder",
    );
}
