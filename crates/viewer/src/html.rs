//! The self-contained HTML page: the player's script and styles (files of this
//! crate, included at build time) and the data as one inline JSON document.

use serde_json::{Value, json};

use crate::episode::Episode;
use crate::markdown::{escape_html, markdown_to_html};
use crate::read::{Input, Results};

const SCRIPT: &str = include_str!("../assets/viewer.js");
const STYLE: &str = include_str!("../assets/viewer.css");

/// At most this many step instants of one episode are embedded: a longer episode
/// keeps every `s`-th instant (and its last and closest-approach instants), each
/// with its exact values, so that the page stays a reasonable size.
pub const MAX_EMBEDDED_INSTANTS: usize = 100_000;

/// The page of `inputs` (episodes drawn together on one canvas, results folders
/// as indexes of their runs), titled `title`.
pub fn page(title: &str, inputs: &[Input]) -> String {
    let mut episodes = Vec::new();
    let mut folders = Vec::new();
    for input in inputs {
        match input {
            Input::Episode(e) => episodes.push(episode_data(e)),
            Input::Results(r) => folders.push(results_data(r)),
        }
    }
    let data = json!({
        "title": title,
        "episodes": episodes,
        "results": folders,
    });
    let mut html = String::with_capacity(SCRIPT.len() + STYLE.len() + 4096);
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    html.push_str("<title>");
    html.push_str(&escape_html(title));
    html.push_str("</title>\n<style>\n");
    html.push_str(STYLE);
    html.push_str("</style>\n</head>\n<body>\n<main id=\"skfacl-viewer\"></main>\n");
    html.push_str("<script type=\"application/json\" id=\"skfacl-data\">");
    html.push_str(&script_safe_json(&data));
    html.push_str("</script>\n<script>\n");
    html.push_str(SCRIPT);
    html.push_str("</script>\n</body>\n</html>\n");
    html
}

/// JSON text that cannot end its `<script>` element: every `<` (only ever inside
/// strings in JSON) is written as the escape `\u003c`, so no `</script>` appears.
pub fn script_safe_json(value: &Value) -> String {
    value.to_string().replace('<', "\\u003c")
}

/// The instants of an episode of `n` instants that the page embeds: all of them up
/// to [`MAX_EMBEDDED_INSTANTS`], else every `stride`-th plus the last and `extra`.
pub fn embedded_instants(n: usize, extra: &[usize]) -> (usize, Vec<usize>) {
    let stride = n.div_ceil(MAX_EMBEDDED_INSTANTS).max(1);
    let mut kept: Vec<usize> = (0..n).step_by(stride).collect();
    if stride > 1 {
        kept.push(n - 1);
        kept.extend(extra.iter().copied().filter(|&k| k < n));
        kept.sort_unstable();
        kept.dedup();
    }
    (stride, kept)
}

fn episode_data(e: &Episode) -> Value {
    let closest: Vec<_> = (0..e.pursuers.len()).filter_map(|i| e.closest(i)).collect();
    let extra: Vec<usize> = closest.iter().map(|c| c.instant).collect();
    let (stride, kept) = embedded_instants(e.len(), &extra);
    let at = |column: &[f64]| encode_f64(kept.iter().map(|&k| column[k]));
    // Per-step values at the instant that ends their step; none at instant 0.
    let steps = |column: &Option<Vec<f64>>| {
        column.as_ref().map(|c| {
            encode_f64(
                kept.iter()
                    .map(|&k| if k == 0 { f64::NAN } else { c[k - 1] }),
            )
        })
    };
    let speed = |track: &crate::episode::Track| {
        track
            .speed
            .or_else(|| crate::episode::estimated_speed(&e.times, &track.x, &track.y))
    };
    let pursuers: Vec<Value> = e
        .pursuers
        .iter()
        .enumerate()
        .map(|(i, p)| {
            json!({
                "x": at(&p.track.x),
                "y": at(&p.track.y),
                "heading": at(&p.track.heading),
                "distance": at(&e.distances(i)),
                "guide": steps(&p.guide_heading),
                "correction": steps(&p.correction),
                "reward": steps(&p.reward),
                "speed": speed(&p.track),
            })
        })
        .collect();
    json!({
        "label": e.label,
        "instants": e.len(),
        "stride": stride,
        "index": encode_f64(kept.iter().map(|&k| k as f64)),
        "time": at(&e.times),
        "evader": {
            "x": at(&e.evader.x),
            "y": at(&e.evader.y),
            "heading": at(&e.evader.heading),
            "speed": speed(&e.evader),
        },
        "pursuers": pursuers,
        "capture_distance": e.capture_distance,
        "goal": e.goal,
        "closest": closest,
    })
}

fn results_data(r: &Results) -> Value {
    json!({
        "name": r.name,
        "documents": r.documents.iter().map(|(name, text)| json!({
            "name": name,
            "html": markdown_to_html(text),
        })).collect::<Vec<_>>(),
        "figures": r.figures.iter().map(|f| json!({
            "name": f.name,
            "uri": format!("data:{};base64,{}", f.mime, base64(&f.bytes)),
        })).collect::<Vec<_>>(),
        "curves": r.curves.iter().map(|c| json!({
            "id": c.id,
            "measure": c.measure,
            "series": c.series.iter().map(|(name, s)| json!({
                "name": name,
                "episode": s.iter().map(|p| p.0).collect::<Vec<_>>(),
                "value": s.iter().map(|p| p.1).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "episodes": r.episodes.iter().map(episode_data).collect::<Vec<_>>(),
    })
}

/// Little-endian IEEE 754 doubles in base64: exact values, about 11 characters
/// each, decoded by the page into a `Float64Array`.
fn encode_f64(values: impl Iterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values.flat_map(f64::to_le_bytes).collect();
    base64(&bytes)
}

/// Standard base64 with padding (RFC 4648), for data URIs and the page's arrays.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (j, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if j <= chunk.len() {
                s.push(char::from(ALPHABET[((n >> shift) & 63) as usize]));
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected, "{input:?}");
        }
    }

    #[test]
    fn json_in_the_page_cannot_close_its_script() {
        let value = json!({"label": "</script><script>alert(1)</script>"});
        let text = script_safe_json(&value);
        assert!(!text.contains('<'), "{text}");
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, value);
    }

    #[test]
    fn long_episodes_keep_every_stride_th_instant_and_the_last() {
        let n = 3 * MAX_EMBEDDED_INSTANTS + 7;
        let (stride, kept) = embedded_instants(n, &[5]);
        assert_eq!(stride, 4);
        assert_eq!(kept.first(), Some(&0));
        assert_eq!(kept.last(), Some(&(n - 1)));
        assert!(kept.contains(&5));
        assert!(kept.len() <= MAX_EMBEDDED_INSTANTS + 2);
        assert!(kept.windows(2).all(|w| w[0] < w[1]));
        let (stride, kept) = embedded_instants(200, &[5]);
        assert_eq!((stride, kept.len()), (1, 200));
    }
}
