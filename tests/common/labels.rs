//! The text labels of an SVG figure as boxes, to check that none runs into
//! another: each `<text>` without a rotation, its width estimated from
//! DejaVu Sans' advances (digits 0.64 em, capitals 0.68, lower case 0.55,
//! `.` and space 0.32, `-` 0.36) plus 1 em of space (half on each side),
//! placed by its `text-anchor`. The old figures' `-10.000-8.000` axes (0.9
//! em apart) are caught; today's none.

/// (left, right, top, bottom, text) of each unrotated label.
pub fn boxes(svg: &str) -> Vec<(f64, f64, f64, f64, String)> {
    let mut out = Vec::new();
    for chunk in svg.split("<text").skip(1) {
        let Some((attrs, rest)) = chunk.split_once('>') else {
            continue;
        };
        let label = rest.split("</text>").next().unwrap_or("").trim();
        let label = label.replace("&apos;", "'").replace("&amp;", "&");
        if attrs.contains("transform") || label.is_empty() {
            continue;
        }
        let attr = |name: &str| -> Option<&str> {
            let key = format!(" {name}=\"");
            let from = attrs.find(&key)? + key.len();
            attrs[from..].split('"').next()
        };
        let num = |name: &str| attr(name).and_then(|v| v.parse::<f64>().ok());
        let (Some(x), Some(y)) = (num("x"), num("y")) else {
            continue;
        };
        let size = num("font-size").unwrap_or(12.0);
        let advance = |c: char| match c {
            '0'..='9' => 0.64,
            '.' | ',' | ':' | ';' | ' ' => 0.32,
            '-' => 0.36,
            c if c.is_uppercase() => 0.68,
            _ => 0.55,
        };
        let width = size * (label.chars().map(advance).sum::<f64>() + 1.0);
        let left = match attr("text-anchor") {
            Some("middle") => x - width / 2.0,
            Some("end") => x - width,
            _ => x,
        };
        out.push((left, left + width, y, y + size, label));
    }
    out
}

/// The pairs of labels whose boxes overlap by more than a pixel each way.
pub fn overlaps(svg: &str) -> Vec<(String, String)> {
    let b = boxes(svg);
    let mut out = Vec::new();
    for i in 0..b.len() {
        for j in i + 1..b.len() {
            let (p, q) = (&b[i], &b[j]);
            if p.0 < q.1 - 1.0 && q.0 < p.1 - 1.0 && p.2 < q.3 - 1.0 && q.2 < p.3 - 1.0 {
                out.push((p.4.clone(), q.4.clone()));
            }
        }
    }
    out
}
