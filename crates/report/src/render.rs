//! Rendering a [`Report`] as text: the `index.html` page (self-contained, inline SVG) and
//! `report.md`. Pure; [`super::write`] puts them on disk.

use std::fmt::Write as _;

use crate::compare::TextTable;
use crate::{Report, Section};

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Escapes text and turns `code` spans into `<code>`.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(s).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            for (j, piece) in part.split("**").enumerate() {
                if j % 2 == 1 {
                    let _ = write!(out, "<b>{piece}</b>");
                } else {
                    out.push_str(piece);
                }
            }
        }
    }
    out
}

fn html_table(t: &TextTable, out: &mut String) {
    let _ = write!(
        out,
        "<div class=\"table\" id=\"{}\"><h3>{}</h3><div class=\"scroll\"><table class=\"t-{}\"><thead><tr>",
        escape(&t.id),
        inline(&t.title),
        escape(&t.id)
    );
    for h in &t.header {
        let _ = write!(out, "<th>{}</th>", inline(h));
    }
    out.push_str("</tr></thead><tbody>");
    for r in &t.rows {
        out.push_str("<tr>");
        for (i, c) in r.iter().enumerate() {
            let class = match c.as_str() {
                "confirmed" => " class=\"v ok\"",
                "contradicted" => " class=\"v bad\"",
                "fragile" | "fragile (ill-conditioned)" => " class=\"v fr\"",
                "not comparable" => " class=\"v na\"",
                _ if i >= 2 => " class=\"num\"",
                _ => "",
            };
            let _ = write!(out, "<td{class}>{}</td>", inline(c));
        }
        out.push_str("</tr>");
    }
    let _ = write!(
        out,
        "</tbody></table></div><p class=\"note\">{} <a href=\"tables/{}.csv\">CSV</a></p></div>",
        inline(&t.note),
        escape(&t.id)
    );
}

fn md_table(t: &TextTable, out: &mut String) {
    let _ = writeln!(out, "### {}\n", t.title);
    let cell = |c: &str| c.replace('|', "\\|");
    let _ = writeln!(
        out,
        "| {} |",
        t.header
            .iter()
            .map(|h| cell(h))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(out, "|{}", "---|".repeat(t.header.len()));
    for r in &t.rows {
        let _ = writeln!(
            out,
            "| {} |",
            r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
        );
    }
    let _ = writeln!(out, "\n{} ([CSV](tables/{}.csv))\n", t.note, t.id);
}

const STYLE: &str = r#"
:root { --ink:#1d2330; --muted:#5b6475; --line:#dde1e8; --ok:#1a7f37; --bad:#c4320a; --na:#6e7781; --fr:#9a6700; --bg:#f6f7f9; }
* { box-sizing: border-box; }
body { margin:0; font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color:var(--ink); background:#fff; line-height:1.5; font-size:15px; }
main { max-width: 1120px; margin: 0 auto; padding: 28px 32px 60px; }
header.top { border-bottom: 3px solid var(--ink); padding-bottom: 14px; margin-bottom: 18px; }
h1 { font-size: 26px; margin: 0 0 6px; line-height:1.25; }
h2 { font-size: 21px; margin: 38px 0 10px; padding-bottom: 4px; border-bottom: 1px solid var(--line); }
h3 { font-size: 16px; margin: 22px 0 8px; }
.sub { color: var(--muted); margin: 0; }
code { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 0.88em; background: var(--bg); padding: 1px 4px; border-radius: 3px; }
.cards { display: flex; gap: 14px; margin: 14px 0 6px; flex-wrap: wrap; }
.card { flex: 1 1 160px; border: 1px solid var(--line); border-radius: 8px; padding: 10px 14px; background: var(--bg); }
.card b { display:block; font-size: 28px; line-height: 1.1; }
.card.ok b { color: var(--ok); } .card.bad b { color: var(--bad); } .card.na b { color: var(--na); } .card.fr b { color: var(--fr); } .card.edge b { color: var(--na); }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; width: 100%; font-size: 13.5px; }
th, td { border-bottom: 1px solid var(--line); padding: 5px 8px; text-align: left; vertical-align: top; }
th { background: var(--bg); font-weight: 600; }
td.num { font-variant-numeric: tabular-nums; white-space: nowrap; }
tbody tr:nth-child(even) td { background: #fbfbfc; }
td.v { font-weight: 700; white-space: nowrap; }
td.v.ok { color: var(--ok); } td.v.bad { color: var(--bad); } td.v.na { color: var(--na); } td.v.fr { color: var(--fr); }
.note { color: var(--muted); font-size: 13px; margin: 4px 0 0; }
figure.fig { margin: 22px auto; max-width: 860px; border: 1px solid var(--line); border-radius: 8px; padding: 10px; }
figure.fig svg { width: 100%; height: auto; display: block; }
figure.small { display:inline-block; width: calc(50% - 10px); max-width: none; margin: 8px 4px; vertical-align: top; }
figcaption { font-size: 13.5px; color: var(--ink); margin-top: 6px; }
figcaption .cmd { display:block; color: var(--muted); margin-top: 3px; }
ul.findings li { margin-bottom: 6px; }
#selfcheck { color: var(--muted); font-size: 11px; white-space: pre-wrap; margin-top: 40px; }
nav.toc { font-size: 13.5px; color: var(--muted); }
nav.toc a { color: inherit; margin-right: 12px; }
table.t-claims { table-layout: fixed; }
table.t-claims td { white-space: normal; }
table.t-claims th:nth-child(1) { width: 10%; } table.t-claims th:nth-child(2) { width: 8%; }
table.t-claims th:nth-child(3) { width: 21%; } table.t-claims th:nth-child(4) { width: 10%; }
table.t-claims th:nth-child(5) { width: 18%; } table.t-claims th:nth-child(6) { width: 11%; }
@media (max-width: 800px) { figure.small { width: 100%; } }
"#;

const EARLY_SCRIPT: &str = r#"<script>
window.__selfcheckErrors = [];
window.addEventListener('error', function (e) { window.__selfcheckErrors.push(String(e.message || e)); });
(function () { var orig = console.error; console.error = function () { window.__selfcheckErrors.push(Array.prototype.join.call(arguments, ' ')); return orig.apply(console, arguments); }; })();
</script>"#;

const CHECK_SCRIPT: &str = r#"<script>
(function () {
  function check() {
    var figs = document.querySelectorAll('figure.fig');
    var bad = [];
    for (var i = 0; i < figs.length; i++) {
      var el = figs[i].querySelector('svg, img');
      var r = el ? el.getBoundingClientRect() : null;
      if (!r || !(r.width > 0) || !(r.height > 0)) { bad.push(figs[i].id || ('figure ' + i)); }
    }
    var status = { figures: figs.length, unrendered: bad, errors: window.__selfcheckErrors,
                   tables: document.querySelectorAll('table').length };
    document.getElementById('selfcheck').textContent = 'spacearm-selfcheck=' + JSON.stringify(status);
    document.documentElement.setAttribute('data-selfcheck',
      bad.length === 0 && window.__selfcheckErrors.length === 0 ? 'ok' : 'fail');
  }
  check();
  window.addEventListener('load', check);
})();
</script>"#;

/// Prepares a plotters SVG for inlining: drops its fixed size so CSS can scale it (the viewBox
/// keeps the aspect ratio).
fn inline_svg(svg: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    let body = &svg[start..];
    match body.find('>') {
        Some(end) => {
            let open = &body[..end];
            let rest = &body[end..];
            let mut attrs = String::new();
            for part in open.trim_start_matches("<svg").split_whitespace() {
                if !(part.starts_with("width=") || part.starts_with("height=")) {
                    attrs.push(' ');
                    attrs.push_str(part);
                }
            }
            // split_whitespace breaks `viewBox="0 0 900 750"` apart; rejoining with spaces restores it.
            format!("<svg role=\"img\"{attrs}{rest}")
        }
        None => body.to_string(),
    }
}

/// What the summary's counts cover.
fn counts_note(report: &Report) -> String {
    let other = report.other_reading_counts();
    let default = spacearm_sim::PaperReading::default().name();
    if other.total() == 0 {
        return format!("Claims judged under the default (`{default}`) reading of the reference.");
    }
    format!(
        "Claims judged under the default (`{default}`) reading of the reference; the {} claims \
         judged again under the other reading ({other}) are listed with it and not counted here.",
        other.total()
    )
}

/// The whole HTML page.
pub fn html(report: &Report) -> String {
    let mut o = String::with_capacity(4 << 20);
    let _ = write!(
        o,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>spacearm reproduction of Mei et al. 2026</title><style>{STYLE}</style>{EARLY_SCRIPT}</head><body><main>"
    );
    let n = report.verdict_counts();
    let _ = write!(
        o,
        "<header class=\"top\"><h1>Reproducing Mei et al. 2026 with spacearm</h1><p class=\"sub\">{}</p><p class=\"sub\">{}</p></header>",
        inline(crate::paper::PAPER),
        inline(&report.settings_line())
    );
    o.push_str("<nav class=\"toc\"><a href=\"#summary\">Summary</a><a href=\"#tables\">Tables</a><a href=\"#figures\">Figures</a><a href=\"#sensitivity\">Sensitivity</a><a href=\"#robustness\">Robustness</a><a href=\"#differences\">Where this differs</a><a href=\"#cases\">Cases and files</a></nav>");
    let _ = write!(
        o,
        "<section id=\"summary\"><h2>Summary: the paper's claims against our runs</h2><div class=\"cards\">{}</div><p class=\"note\">{}</p>",
        n.items()
            .iter()
            .zip(["ok", "bad", "fr", "fr", "na", "edge"])
            .map(|((words, count), class)| format!(
                "<div class=\"card {class}\"><b>{count}</b>{}</div>",
                escape(words)
            ))
            .collect::<String>(),
        inline(&counts_note(report))
    );
    o.push_str("<ul class=\"findings\">");
    for f in &report.findings {
        let _ = write!(o, "<li>{}</li>", inline(f));
    }
    o.push_str("</ul>");
    html_table(&report.claims_table(), &mut o);
    o.push_str("</section>");
    for section in &report.sections {
        match section {
            Section::Heading { id, title, text } => {
                let _ = write!(o, "<h2 id=\"{id}\">{}</h2>", inline(title));
                for p in text {
                    let _ = write!(o, "<p>{}</p>", inline(p));
                }
            }
            Section::Table(t) => html_table(t, &mut o),
            Section::Figure(f) => {
                let _ = write!(
                    o,
                    "<figure class=\"fig{}\" id=\"{}\">{}<figcaption><b>{}</b> {}<span class=\"cmd\">{}</span></figcaption></figure>",
                    if f.small { " small" } else { "" },
                    escape(&f.id),
                    inline_svg(&f.svg),
                    inline(&f.title),
                    inline(&f.caption),
                    inline(&f.command)
                );
            }
            Section::List(items) => {
                o.push_str("<ul>");
                for i in items {
                    let _ = write!(o, "<li>{}</li>", inline(i));
                }
                o.push_str("</ul>");
            }
            Section::Links(items) => {
                o.push_str("<ul>");
                for (text, href, note) in items {
                    let _ = write!(
                        o,
                        "<li><a href=\"{}\">{}</a> — {}</li>",
                        escape(href),
                        inline(text),
                        inline(note)
                    );
                }
                o.push_str("</ul>");
            }
        }
    }
    let _ = writeln!(
        o,
        "<pre id=\"selfcheck\">selfcheck pending</pre></main>{CHECK_SCRIPT}</body></html>"
    );
    o
}

/// The same report in Markdown, figures linked as files under `figures/`.
pub fn markdown(report: &Report) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# Reproducing Mei et al. 2026 with spacearm\n");
    let _ = writeln!(o, "{}\n\n{}\n", crate::paper::PAPER, report.settings_line());
    let _ = writeln!(
        o,
        "## Summary: the paper's claims against our runs\n\n**{}.** {}\n",
        report.verdict_counts(),
        counts_note(report)
    );
    for f in &report.findings {
        let _ = writeln!(o, "- {f}");
    }
    o.push('\n');
    md_table(&report.claims_table(), &mut o);
    for section in &report.sections {
        match section {
            Section::Heading { title, text, .. } => {
                let _ = writeln!(o, "## {title}\n");
                for p in text {
                    let _ = writeln!(o, "{p}\n");
                }
            }
            Section::Table(t) => md_table(t, &mut o),
            Section::Figure(f) => {
                let _ = writeln!(
                    o,
                    "![{}]({})\n\n**{}** {} {}\n",
                    f.title, f.file, f.title, f.caption, f.command
                );
            }
            Section::List(items) => {
                for i in items {
                    let _ = writeln!(o, "- {i}");
                }
                o.push('\n');
            }
            Section::Links(items) => {
                for (text, href, note) in items {
                    let _ = writeln!(o, "- [{text}]({href}) — {note}");
                }
                o.push('\n');
            }
        }
    }
    o
}
