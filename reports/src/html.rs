//! HTML helpers for tables and reports: the inline style sheet, a page
//! skeleton and a tiny Markdown subset for report paragraphs.

use crate::escape::escape_html;

/// Inline style sheet: no external fonts or resources. Tables are set
/// compact (smaller font, header cells that wrap between words, the paper's
/// value on a line beneath ours) so they fit the 1040 px column; a table
/// that still does not scrolls inside its own `div.table-wrap`, never the
/// page. Header words are not broken to squeeze a column (`break-word`, not
/// `anywhere`, which lets a table shrink a header to one letter a line):
/// a table too wide for its words is one to lay out otherwise
/// ([`crate::Table::estimated_width_px`]).
pub(crate) const CSS: &str = "\
body{font-family:-apple-system,'Segoe UI','DejaVu Sans',Helvetica,Arial,sans-serif;\
color:#222;background:#fff;max-width:1040px;margin:2em auto;padding:0 1.2em;line-height:1.5}\
h1{font-size:1.9em;border-bottom:2px solid #333;padding-bottom:.2em}\
h2{font-size:1.4em;margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:.15em}\
nav ol{margin:.3em 0 1.5em}\
code{background:#f3f3f3;padding:0 .25em;border-radius:3px;font-size:.92em}\
div.table-wrap{max-width:100%;overflow-x:auto;margin:1em 0}\
table{border-collapse:collapse;font-size:.84em;line-height:1.3;max-width:100%}\
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0;font-size:1.1em}\
th,td{border:1px solid #bbb;padding:.25em .4em;vertical-align:top}\
th{background:#f0f0f0;text-align:left;white-space:normal;overflow-wrap:break-word;hyphens:auto}\
td{overflow-wrap:break-word}\
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
td.missing{color:#999;text-align:center}\
span.ref{display:block;color:#666;font-size:.88em;white-space:nowrap}\
p.note{color:#555;font-size:.9em;margin:.2em 0}\
figure{margin:1.5em 0;text-align:center}\
figure img{max-width:100%;height:auto;border:1px solid #e4e4e4}\
figcaption{color:#444;font-size:.95em;margin-top:.4em}\
";

/// A complete HTML5 document with the inline style sheet.
pub(crate) fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape_html(title)
    )
}

/// Renders report prose: blank lines separate paragraphs, paragraphs whose
/// lines all start with `- ` or `* ` become lists, and `` `code` `` and
/// `**bold**` spans are honoured. Everything else is escaped text.
pub(crate) fn prose_to_html(text: &str) -> String {
    let mut out = String::new();
    let mut block: Vec<&str> = Vec::new();
    let flush = |block: &mut Vec<&str>, out: &mut String| {
        if block.is_empty() {
            return;
        }
        let is_list = block
            .iter()
            .all(|l| l.starts_with("- ") || l.starts_with("* "));
        if is_list {
            out.push_str("<ul>\n");
            for l in block.iter() {
                out.push_str(&format!("<li>{}</li>\n", inline(&l[2..])));
            }
            out.push_str("</ul>\n");
        } else {
            out.push_str(&format!("<p>{}</p>\n", inline(&block.join(" "))));
        }
        block.clear();
    };
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() {
            flush(&mut block, &mut out);
        } else {
            block.push(line);
        }
    }
    flush(&mut block, &mut out);
    out
}

/// Escapes `s` and applies `code` and **bold** spans.
fn inline(s: &str) -> String {
    let parts: Vec<&str> = s.split('`').collect();
    let n = parts.len();
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        let odd = i % 2 == 1;
        // An even number of parts means the last backtick has no partner.
        let unmatched = odd && n.is_multiple_of(2) && i == n - 1;
        if odd && !unmatched {
            out.push_str(&format!("<code>{}</code>", escape_html(part)));
        } else {
            if unmatched {
                out.push('`');
            }
            out.push_str(&bold(&escape_html(part)));
        }
    }
    out
}

fn bold(escaped: &str) -> String {
    let parts: Vec<&str> = escaped.split("**").collect();
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        if i % 2 == 1 && i + 1 < parts.len() {
            out.push_str(&format!("<strong>{part}</strong>"));
        } else {
            if i % 2 == 1 {
                out.push_str("**");
            }
            out.push_str(part);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prose_to_html_handles_code_bold_lists_and_escapes() {
        let html = prose_to_html("A **bold** `x<y` <b>\n\n- one\n- two");
        assert_eq!(
            html,
            "<p>A <strong>bold</strong> <code>x&lt;y</code> &lt;b&gt;</p>\n<ul>\n<li>one</li>\n<li>two</li>\n</ul>\n"
        );
    }

    #[test]
    fn prose_to_html_keeps_unbalanced_markers_literal() {
        assert_eq!(prose_to_html("a ` b"), "<p>a ` b</p>\n");
        assert_eq!(prose_to_html("a ** b"), "<p>a ** b</p>\n");
    }
}
