//! What the report's tables and figures hold, checked on the text of its HTML (the page as
//! written, or the DOM a browser dumps after loading it). Pure: [`problems`] lists what is
//! wrong, and the doctoring helpers break a good page on purpose, so that a test can show the
//! check catches it. Unit-tested in `tests/report_content.rs`.
//!
//! The rules:
//! - no table cell holds a non-finite number (`NaN`, `inf`, `infinity`, any case);
//! - no numeric cell (`td.num`) is empty;
//! - in a column that holds numbers (see [`numeric_column`]) every cell is a number, a list of
//!   numbers (`2.7 / 1.8 / 2.1`, `[1.8, -0.6, 0.7]`) or `—` (missing), with at most a `%`,
//!   `×` or `s` unit;
//! - every figure holds an SVG (or an image) that draws at least one data mark: a polyline of
//!   three or more points (plotters draws axes, ticks and legend samples with two), a circle,
//!   or a box in a colour (not grey, black or white); no mark has a non-finite coordinate.

/// Everything wrong with the report page `html`, one line each (empty when it is fine).
pub fn problems(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (attrs, table) in elements(html, "table") {
        check_table(&attr(attrs, "class").unwrap_or_default(), table, &mut out);
    }
    let mut figures = 0;
    for (attrs, figure) in elements(html, "figure") {
        let class = attr(attrs, "class").unwrap_or_default();
        if class.split_whitespace().any(|c| c == "fig") {
            figures += 1;
            let id = attr(attrs, "id").unwrap_or_else(|| format!("figure {figures}"));
            check_figure(&id, figure, &mut out);
        }
    }
    if figures == 0 {
        out.push("the page has no figure".into());
    }
    out
}

/// The figure that a short report leaves empty, and why: at the tests' durations (1 s or less)
/// no coordinate converges within δ, so the robustness study's CDF of convergence times has
/// nothing to draw.
pub const SHORT_RUN_EMPTY: &str = "robustness-cdf-convergence_time";

/// [`problems`] of a report run for 1 s or less: [`SHORT_RUN_EMPTY`] may draw nothing, if its
/// caption says that every value is missing (72 per controller: 24 runs × 3 coordinates).
pub fn problems_of_short_report(html: &str) -> Vec<String> {
    let expected = format!("figure {SHORT_RUN_EMPTY}: draws no data");
    let caption = elements(html, "figure")
        .into_iter()
        .find(|(attrs, _)| attr(attrs, "id").as_deref() == Some(SHORT_RUN_EMPTY))
        .map(|(_, f)| text(f))
        .unwrap_or_default();
    let explained = ["NFTSMC", "NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"]
        .iter()
        .all(|c| caption.contains(&format!("{c}: 72 missing values")));
    problems(html)
        .into_iter()
        .filter(|p| !(explained && *p == expected))
        .collect()
}

fn check_table(class: &str, table: &str, out: &mut Vec<String>) {
    let name = class.strip_prefix("t-").unwrap_or(class);
    let header: Vec<String> = elements(table, "th").iter().map(|(_, t)| text(t)).collect();
    for (r, (_, row)) in elements(table, "tr").iter().enumerate() {
        for (c, (attrs, cell)) in elements(row, "td").iter().enumerate() {
            let value = text(cell);
            let heading = header.get(c).map_or("?", String::as_str);
            let at = || format!("table {name}, row {r}, column `{heading}`");
            if let Some(bad) = non_finite(&value) {
                out.push(format!("{}: `{value}` holds {bad}", at()));
            } else if value.trim().is_empty()
                && attr(attrs, "class").is_some_and(|c| c.split_whitespace().any(|c| c == "num"))
            {
                out.push(format!("{}: empty", at()));
            } else if numeric_column(heading) && !is_number_cell(&value) {
                out.push(format!("{}: `{value}` is not a number", at()));
            }
        }
    }
}

/// Does a column headed `heading` hold numbers? When the heading names a unit in parentheses
/// (`Convergence time (s) ours`, `paper overall (printed)`), when it is a paper or ours column
/// of an improvements table (`paper q0`, `ours overall`), an improvement (`t_c improvement`),
/// one of the robustness table's counts and ratios, or the tuning table's gains.
pub fn numeric_column(heading: &str) -> bool {
    heading.contains('(')
        || heading.starts_with("paper ")
        || heading.starts_with("ours ")
        || heading.ends_with(" improvement")
        || [
            "failed runs",
            "convergence lost",
            "growth",
            "tail",
            "paper",
            "tuned",
        ]
        .contains(&heading)
}

/// Is `cell` a number, a list of numbers or `—`, each with at most a `%`, `×` or `s` unit?
pub fn is_number_cell(cell: &str) -> bool {
    let items: Vec<&str> = cell
        .split(|c: char| c.is_whitespace() || matches!(c, '/' | ',' | '[' | ']'))
        .filter(|t| !t.is_empty() && !matches!(*t, "%" | "s"))
        .collect();
    !items.is_empty()
        && items.iter().all(|t| {
            let t = t.trim_end_matches(['%', '×']);
            t == "—" || t.parse::<f64>().is_ok_and(f64::is_finite)
        })
}

/// The first word of `s` that spells a non-finite number, if any.
fn non_finite(s: &str) -> Option<String> {
    s.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
        .find(|w| {
            let w = w.to_ascii_lowercase();
            matches!(w.as_str(), "nan" | "inf" | "infinity")
        })
        .map(str::to_string)
}

fn check_figure(id: &str, figure: &str, out: &mut Vec<String>) {
    let Some((_, svg)) = elements(figure, "svg").into_iter().next() else {
        if !figure.contains("<img") {
            out.push(format!("figure {id}: no SVG or image"));
        }
        return;
    };
    let mut marks = 0;
    for tag in ["polyline", "circle", "rect", "path", "line"] {
        for attrs in start_tags(svg, tag) {
            let geometry = [
                "points", "d", "x", "y", "x1", "x2", "y1", "y2", "cx", "cy", "r",
            ]
            .iter()
            .filter_map(|a| attr(attrs, a))
            .collect::<Vec<_>>()
            .join(" ");
            if let Some(bad) = non_finite(&geometry) {
                out.push(format!("figure {id}: a <{tag}> has the coordinate {bad}"));
                continue;
            }
            let counts = match tag {
                "polyline" => attr(attrs, "points").is_some_and(|p| points(&p) >= 3),
                "circle" => true,
                "rect" => ["fill", "stroke"]
                    .iter()
                    .filter_map(|a| attr(attrs, a))
                    .any(|c| coloured(&c)),
                _ => false,
            };
            marks += usize::from(counts);
        }
    }
    if marks == 0 {
        out.push(format!("figure {id}: draws no data"));
    }
}

/// The number of `x,y` points in a polyline's `points`.
fn points(p: &str) -> usize {
    p.split_whitespace().filter(|xy| xy.contains(',')).count()
}

/// Is `c` a colour other than black, white or a grey (`#rgb` or `#rrggbb`)?
fn coloured(c: &str) -> bool {
    let Some(hex) = c.trim().strip_prefix('#') else {
        return false;
    };
    let channels: Vec<String> = match hex.len() {
        3 => hex.chars().map(|ch| ch.to_string().repeat(2)).collect(),
        6 => (0..3).map(|i| hex[2 * i..2 * i + 2].to_string()).collect(),
        _ => return false,
    };
    let v: Vec<Option<u8>> = channels
        .iter()
        .map(|h| u8::from_str_radix(h, 16).ok())
        .collect();
    v.iter().all(Option::is_some) && !(v[0] == v[1] && v[1] == v[2])
}

/// The elements `<tag …>…</tag>` of `html` (not nested in one another): their attribute text
/// and their content.
pub fn elements<'a>(html: &'a str, tag: &str) -> Vec<(&'a str, &'a str)> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = find_tag(rest, &open) {
        let after = &rest[i + open.len()..];
        let Some(end) = after.find('>') else { break };
        let attrs = &after[..end];
        let body = &after[end + 1..];
        if attrs.ends_with('/') {
            out.push((attrs, ""));
            rest = body;
            continue;
        }
        let Some(stop) = body.find(&close) else { break };
        out.push((attrs, &body[..stop]));
        rest = &body[stop + close.len()..];
    }
    out
}

/// The attribute text of every start tag `<tag …>` in `html`.
fn start_tags<'a>(html: &'a str, tag: &str) -> Vec<&'a str> {
    let open = format!("<{tag}");
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = find_tag(rest, &open) {
        let after = &rest[i + open.len()..];
        let end = after.find('>').unwrap_or(after.len());
        out.push(&after[..end]);
        rest = &after[end..];
    }
    out
}

/// Where `open` (`<td`) starts a tag of that name (not `<tdx`).
fn find_tag(s: &str, open: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = s[from..].find(open) {
        let at = from + i;
        match s[at + open.len()..].chars().next() {
            Some(c) if c.is_whitespace() || c == '>' || c == '/' => return Some(at),
            None => return None,
            _ => from = at + open.len(),
        }
    }
    None
}

/// The value of attribute `name` in a start tag's attribute text, unescaped.
pub fn attr(attrs: &str, name: &str) -> Option<String> {
    let mut rest = attrs;
    loop {
        let i = rest.find(&format!("{name}=\""))?;
        let before = rest[..i].chars().next_back();
        let value = &rest[i + name.len() + 2..];
        let end = value.find('"')?;
        if before.is_none_or(char::is_whitespace) {
            return Some(unescape(&value[..end]));
        }
        rest = &value[end..];
    }
}

/// The text of an HTML fragment: tags dropped, entities unescaped.
pub fn text(fragment: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in fragment.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    unescape(&out)
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&nbsp;", " ")
        .replace("&amp;", "&")
}

/// `html` with the first cell of the first numeric column of table `table` (its id, e.g.
/// `table4`) replaced by `value`: a broken report for the check to catch.
pub fn with_cell(html: &str, table: &str, value: &str) -> String {
    let start = html
        .find(&format!("class=\"t-{table}\""))
        .unwrap_or_else(|| panic!("no table {table}"));
    let body = start + html[start..].find("<tbody>").expect("a body");
    let cell = body
        + html[body..]
            .find("<td class=\"num\">")
            .expect("a numeric cell");
    let inner = cell + "<td class=\"num\">".len();
    let end = inner + html[inner..].find("</td>").unwrap();
    format!("{}{value}{}", &html[..inner], &html[end..])
}

/// `html` with figure `id` drawing nothing: its polylines cut to their first two points (so
/// axes and legend samples stay as they were), its circles and its coloured boxes removed.
pub fn with_empty_figure(html: &str, id: &str) -> String {
    let start = html
        .find(&format!("<figure class=\"fig\" id=\"{id}\""))
        .or_else(|| html.find(&format!("id=\"{id}\"")))
        .unwrap_or_else(|| panic!("no figure {id}"));
    let end = start + html[start..].find("</figure>").unwrap();
    let mut fig = String::new();
    let mut rest = &html[start..end];
    while let Some(i) = rest.find('<') {
        fig.push_str(&rest[..i]);
        let tag_end = i + rest[i..].find('>').map_or(rest.len() - i, |e| e + 1);
        let tag = &rest[i..tag_end];
        let name: String = tag[1..]
            .chars()
            .take_while(char::is_ascii_alphanumeric)
            .collect();
        let attrs = &tag[1 + name.len()..];
        match name.as_str() {
            "polyline" => match attr(attrs, "points") {
                Some(p) => {
                    let two: Vec<&str> = p.split_whitespace().take(2).collect();
                    fig.push_str(&tag.replace(&p, &two.join(" ")));
                }
                None => fig.push_str(tag),
            },
            "circle" => {}
            "rect"
                if ["fill", "stroke"]
                    .iter()
                    .filter_map(|a| attr(attrs, a))
                    .any(|c| coloured(&c)) => {}
            _ => fig.push_str(tag),
        }
        rest = &rest[tag_end..];
    }
    fig.push_str(rest);
    format!("{}{fig}{}", &html[..start], &html[end..])
}
