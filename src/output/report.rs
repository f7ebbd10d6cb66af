//! `report_<command>.html`: one self-contained page per command's output, readable offline. It holds the
//! printed summary, every figure of the folder (its SVG embedded as a data URI, so the page
//! travels alone) and the list of files; no scripts, no styles or fonts from the network.

use base64::Engine;

/// The report page of a `command` run of `scenario`: the printed `summary`, its `warnings`
/// (what makes a result doubtful, which the CLI prints on stderr) and the figures among `files`
/// (every .svg, in order).
pub fn report_html(
    command: &str,
    scenario: &str,
    summary: &str,
    warnings: &[String],
    files: &[(String, Vec<u8>)],
) -> Vec<u8> {
    let mut page = String::new();
    let title = format!("seismic {command}: {scenario}");
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str(&format!("<title>{}</title>\n", escape(&title)));
    page.push_str(
        "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}\
         pre{background:#f6f6f6;padding:1em;overflow-x:auto;font-size:13px}\
         figure{margin:2em 0}img{max-width:100%;height:auto;border:1px solid #ddd}\
         figcaption{font-size:13px;color:#555}</style>\n</head>\n<body>\n",
    );
    page.push_str(&format!("<h1>{}</h1>\n", escape(&title)));
    page.push_str(&format!(
        "<p>Written by seismic {} (SI units throughout; every table is also in the folder's CSV and JSON files).</p>\n",
        env!("CARGO_PKG_VERSION")
    ));
    page.push_str("<h2>Summary</h2>\n<pre>");
    page.push_str(&escape(summary));
    page.push_str("</pre>\n");
    if !warnings.is_empty() {
        page.push_str("<h2>Warnings</h2>\n<ul>\n");
        for w in warnings {
            page.push_str(&format!("<li>{}</li>\n", escape(w)));
        }
        page.push_str("</ul>\n");
    }
    let figures: Vec<&(String, Vec<u8>)> = files.iter().filter(|(n, _)| n.ends_with(".svg")).collect();
    if !figures.is_empty() {
        page.push_str("<h2>Figures</h2>\n");
    }
    for (name, svg) in figures {
        let data = base64::engine::general_purpose::STANDARD.encode(svg);
        let stem = name.trim_end_matches(".svg");
        page.push_str(&format!(
            "<figure id=\"{id}\"><img src=\"data:image/svg+xml;base64,{data}\" alt=\"{alt}\" width=\"960\">\
             <figcaption>{file} (also {stem}.png)</figcaption></figure>\n",
            id = escape(stem),
            alt = escape(stem),
            file = escape(name),
            stem = escape(stem),
        ));
    }
    page.push_str("<h2>Files</h2>\n<ul>\n");
    for (name, _) in files {
        page.push_str(&format!("<li><a href=\"{}\">{}</a></li>\n", href(name), escape(name)));
    }
    page.push_str("</ul>\n</body>\n</html>\n");
    page.into_bytes()
}

/// A file name as a relative link: every byte outside the URL's unreserved set percent-encoded
/// (a record named "quake#1 50%" must not start a fragment).
fn href(name: &str) -> String {
    name.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' => (b as char).to_string(),
            _ => format!("%{b:02X}"),
        })
        .collect()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
