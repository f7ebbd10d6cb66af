//! `report_<command>.html`: one self-contained page per command's output, readable offline. It holds the
//! printed summary, every figure of the folder (its SVG embedded as a data URI, so the page
//! travels alone) and the list of files; no scripts, no styles or fonts from the network.

use base64::Engine;

/// The report page of a `command` run of `scenario`: the printed `summary` and the figures
/// among `files` (every .svg, in order).
pub fn report_html(command: &str, scenario: &str, summary: &str, files: &[(String, Vec<u8>)]) -> Vec<u8> {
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
        page.push_str(&format!("<li><a href=\"{0}\">{0}</a></li>\n", escape(name)));
    }
    page.push_str("</ul>\n</body>\n</html>\n");
    page.into_bytes()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
