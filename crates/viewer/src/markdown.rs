//! The markdown the reports use, as HTML: headings, paragraphs, bullet lists,
//! pipe tables, fenced code and inline code. Everything else is kept as text
//! (escaped), so a report always shows, if plainly.

/// `text` (a report's markdown) as HTML.
pub fn markdown_to_html(text: &str) -> String {
    let mut html = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if trimmed.starts_with("```") {
            html.push_str("<pre>");
            for code in lines.by_ref() {
                if code.trim_start().starts_with("```") {
                    break;
                }
                html.push_str(&escape_html(code));
                html.push('\n');
            }
            html.push_str("</pre>\n");
        } else if let Some(level) = heading_level(trimmed) {
            let body = trimmed[level..].trim();
            html.push_str(&format!("<h{0}>{1}</h{0}>\n", level + 2, inline(body)));
        } else if trimmed.starts_with('|') {
            let mut rows = vec![trimmed];
            while let Some(next) = lines.peek().map(|l| l.trim()) {
                if !next.starts_with('|') {
                    break;
                }
                rows.push(next);
                lines.next();
            }
            html.push_str(&table(&rows));
        } else if trimmed.starts_with("- ") || trimmed.starts_with("* ") {
            html.push_str("<ul>\n");
            let mut item = trimmed[2..].to_owned();
            while let Some(next) = lines.peek().map(|l| l.trim()) {
                if next.is_empty() {
                    break;
                }
                if next.starts_with("- ") || next.starts_with("* ") {
                    html.push_str(&format!("<li>{}</li>\n", inline(&item)));
                    item = next[2..].to_owned();
                } else {
                    item.push(' ');
                    item.push_str(next);
                }
                lines.next();
            }
            html.push_str(&format!("<li>{}</li>\n</ul>\n", inline(&item)));
        } else {
            let mut paragraph = trimmed.to_owned();
            while let Some(next) = lines.peek().map(|l| l.trim()) {
                if next.is_empty()
                    || next.starts_with('|')
                    || next.starts_with("```")
                    || heading_level(next).is_some()
                {
                    break;
                }
                paragraph.push(' ');
                paragraph.push_str(next);
                lines.next();
            }
            html.push_str(&format!("<p>{}</p>\n", inline(&paragraph)));
        }
    }
    html
}

fn heading_level(line: &str) -> Option<usize> {
    let level = line.chars().take_while(|&c| c == '#').count();
    (1..=4)
        .contains(&level)
        .then_some(level)
        .filter(|&l| line[l..].starts_with(' '))
}

fn cells(row: &str) -> Vec<&str> {
    let inner = row.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    inner.split('|').map(str::trim).collect()
}

fn table(rows: &[&str]) -> String {
    let is_rule = |row: &str| {
        cells(row)
            .iter()
            .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':')))
    };
    let mut html = String::from("<table>\n");
    let (head, body) = if rows.len() > 1 && is_rule(rows[1]) {
        (Some(rows[0]), &rows[2..])
    } else {
        (None, rows)
    };
    if let Some(head) = head {
        html.push_str("<thead><tr>");
        for c in cells(head) {
            html.push_str(&format!("<th>{}</th>", inline(c)));
        }
        html.push_str("</tr></thead>\n");
    }
    html.push_str("<tbody>\n");
    for row in body {
        html.push_str("<tr>");
        for c in cells(row) {
            html.push_str(&format!("<td>{}</td>", inline(c)));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody></table>\n");
    html
}

/// Inline code spans and `**bold**`; the rest escaped.
fn inline(text: &str) -> String {
    let mut html = String::new();
    for (i, part) in text.split('`').enumerate() {
        if i % 2 == 1 {
            html.push_str(&format!("<code>{}</code>", escape_html(part)));
        } else {
            for (j, piece) in part.split("**").enumerate() {
                if j % 2 == 1 {
                    html.push_str(&format!("<b>{}</b>", escape_html(piece)));
                } else {
                    html.push_str(&escape_html(piece));
                }
            }
        }
    }
    html
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML.
pub fn escape_html(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            _ => s.push(c),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_headings_and_code_become_html_and_text_is_escaped() {
        let html = markdown_to_html(
            "# Title\n\nA <b> paragraph\nwith `x<y`.\n\n| a | b |\n|---|--:|\n| 1 | 2 |\n",
        );
        assert!(html.contains("<h3>Title</h3>"), "{html}");
        assert!(
            html.contains("<p>A &lt;b&gt; paragraph with <code>x&lt;y</code>.</p>"),
            "{html}"
        );
        assert!(html.contains("<th>a</th><th>b</th>"), "{html}");
        assert!(html.contains("<td>1</td><td>2</td>"), "{html}");
        assert!(!html.contains("<b> "), "{html}");
    }
}
