//! A small HTML writer for the report: escaped text, headings, key-value and column tables,
//! preformatted text and images embedded as `data:` URIs, into one string. The page has no
//! script and loads nothing from outside itself.

use base64::Engine as _;

/// The style sheet of the page (inline: the page is one file).
const STYLE: &str = "\
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:72em;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}td.n{text-align:right;font-variant-numeric:tabular-nums}
pre{background:#f7f7f7;border:1px solid #ddd;padding:.7em;overflow-x:auto;font-size:.85em}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{font-size:.85em;color:#555}.note{color:#555;font-size:.9em}
.bad{color:#a00}";

/// `text` with the five HTML-special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A cell of a table: text, or a number (right-aligned).
pub enum Cell {
    /// Text, escaped.
    Text(String),
    /// A number as text, right-aligned.
    Num(String),
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }
}

/// The page being written.
pub struct Page {
    body: String,
    title: String,
}

impl Page {
    /// An empty page titled `title`.
    pub fn new(title: &str) -> Page {
        Page {
            body: format!("<h1>{}</h1>\n", escape(title)),
            title: title.to_string(),
        }
    }

    /// A section heading, its `id` the anchor (`report.html#figures`) of the section.
    pub fn heading(&mut self, id: &str, text: &str) {
        self.body.push_str(&format!(
            "<h2 id=\"{}\">{}</h2>\n",
            escape(id),
            escape(text)
        ));
    }

    /// A paragraph of text (`class` `note` or `bad`, or none).
    pub fn paragraph(&mut self, text: &str, class: Option<&str>) {
        match class {
            Some(c) => self
                .body
                .push_str(&format!("<p class=\"{c}\">{}</p>\n", escape(text))),
            None => self.body.push_str(&format!("<p>{}</p>\n", escape(text))),
        }
    }

    /// Preformatted text (a study file).
    pub fn pre(&mut self, text: &str) {
        self.body
            .push_str(&format!("<pre>{}</pre>\n", escape(text)));
    }

    /// A table with a header row.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<Cell>]) {
        self.body.push_str("<table>\n<tr>");
        for h in header {
            self.body.push_str(&format!("<th>{}</th>", escape(h)));
        }
        self.body.push_str("</tr>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for cell in row {
                match cell {
                    Cell::Text(t) => self.body.push_str(&format!("<td>{}</td>", escape(t))),
                    Cell::Num(t) => self
                        .body
                        .push_str(&format!("<td class=\"n\">{}</td>", escape(t))),
                }
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
    }

    /// A PNG image, embedded, with its caption.
    pub fn png(&mut self, png: &[u8], caption: &str) {
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        self.body.push_str(&format!(
            "<figure><img alt=\"{c}\" src=\"data:image/png;base64,{data}\"><figcaption>{c}</figcaption></figure>\n",
            c = escape(caption)
        ));
    }

    /// The whole document.
    pub fn finish(self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n{STYLE}\n</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            escape(&self.title),
            self.body
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_everywhere() {
        let mut p = Page::new("a <b> & \"c\"");
        p.heading("x", "<h2>");
        p.paragraph("x < y", Some("note"));
        p.pre("[base]\nname = \"<script>\"");
        p.table(
            &["<k>"],
            &[vec![
                Cell::text("=HYPERLINK(\"x\")<"),
                Cell::Num("1<".into()),
            ]],
        );
        p.png(&[0x89, b'P', b'N', b'G'], "fig <1>");
        let html = p.finish();
        assert!(!html.contains("<script>") && !html.contains("<b>") && !html.contains("<k>"));
        assert!(html.contains("a &lt;b&gt; &amp; &quot;c&quot;"));
        assert!(
            html.contains("src=\"data:image/png;base64,iVBORw==\""),
            "{html}"
        );
        assert!(html.starts_with("<!DOCTYPE html>") && html.ends_with("</html>\n"));
    }
}
