//! The layout of LaTeX rows on a page: the width of math source as it
//! renders, estimated in average glyphs, and `align*` rows broken where
//! they run past a width.

/// The width of LaTeX math `src` as it renders, in average glyphs: a
/// letter, digit or delimiter is 1, a binary operator with its spacing 1.8,
/// a sub- or superscript 0.7 of its content, a fraction the wider of its
/// numerator and denominator; `\left`, `\right`, braces, spaces and thin
/// spaces (almost) nothing, nor an `\intertext` (a line of its own).
/// Unbalanced source (a piece of a row) is measured as far as it goes.
///
/// ```
/// use pendula::symbolic::layout::rendered_width;
/// // 44 characters of source, 6.9 glyphs: the parentheses 2, Ω 1, its
/// // square 0.7, the minus 1.8, the 1 1, the fraction's padding 0.4
/// let w = rendered_width("\\frac{\\left(\\Omega^{2} - 1\\right)}{\\delta}");
/// assert!((w - 6.9).abs() < 1e-9, "{w}");
/// ```
pub fn rendered_width(src: &str) -> f64 {
    let mut i = 0;
    Measure {
        s: src.as_bytes(),
        i: &mut i,
    }
    .run(1.0, false)
}

struct Measure<'a, 'b> {
    s: &'a [u8],
    i: &'b mut usize,
}

impl Measure<'_, '_> {
    /// Glyphs until the end, or past the `}` closing the current group.
    fn run(&mut self, scale: f64, group: bool) -> f64 {
        let mut w = 0.0;
        while *self.i < self.s.len() {
            let c = self.s[*self.i];
            *self.i += 1;
            w += match c {
                b'}' if group => return w,
                b'}' | b' ' | b'&' | b'\n' => 0.0,
                b'{' => self.run(scale, true),
                b'^' | b'_' => self.argument(scale * 0.7),
                b'\\' => self.command(scale),
                b'+' | b'-' | b'=' | b'<' | b'>' => 1.8 * scale,
                b',' | b';' | b'.' => 0.5 * scale,
                _ => scale,
            };
        }
        w
    }

    /// A command's argument: a group, a command, or one character.
    fn argument(&mut self, scale: f64) -> f64 {
        match self.s.get(*self.i) {
            None => 0.0,
            Some(b'{') => {
                *self.i += 1;
                self.run(scale, true)
            }
            Some(b'\\') => {
                *self.i += 1;
                self.command(scale)
            }
            Some(_) => {
                *self.i += 1;
                scale
            }
        }
    }

    /// A command, its backslash read.
    fn command(&mut self, scale: f64) -> f64 {
        let start = *self.i;
        while self.s.get(*self.i).is_some_and(u8::is_ascii_alphabetic) {
            *self.i += 1;
        }
        if *self.i == start {
            // `\,`, `\;`, `\\`, `\{`: one character
            let c = self.s.get(*self.i).copied();
            *self.i += 1;
            return match c {
                Some(b'{' | b'}' | b'|') => scale,
                _ => 0.2 * scale,
            };
        }
        let name = &self.s[start..*self.i];
        match name {
            b"frac" | b"dfrac" | b"tfrac" => {
                let top = self.argument(scale);
                let bottom = self.argument(scale);
                top.max(bottom) + 0.4 * scale
            }
            b"left" | b"right" => match self.s.get(*self.i) {
                Some(b'.') => {
                    *self.i += 1;
                    0.0
                }
                Some(_) => self.argument(scale),
                None => 0.0,
            },
            b"mathrm" | b"text" | b"mathit" | b"operatorname" | b"mathbf" => self.argument(scale),
            b"sqrt" => self.argument(scale) + scale,
            // a line of text of its own, above the row
            b"intertext" => {
                self.argument(scale);
                0.0
            }
            b"quad" => 2.0 * scale,
            b"qquad" => 4.0 * scale,
            b"allowbreak" | b"displaystyle" | b"limits" => 0.0,
            b"cdot" | b"times" | b"pm" | b"mp" => 1.8 * scale,
            b"ldots" | b"cdots" | b"dots" => 3.0 * scale,
            b"sin" | b"cos" | b"tan" | b"exp" | b"log" => 3.0 * scale,
            b"ln" => 2.0 * scale,
            b"sinh" | b"cosh" | b"tanh" => 4.0 * scale,
            // a Greek letter or a symbol
            _ => scale,
        }
    }
}

/// The width of a line of the documents' math, in [`rendered_width`] glyphs:
/// 16 cm of 10 pt type (`latex_document`'s page) holds 69 glyphs of 6.6 pt,
/// the widest measured on the bundled documents (5.9 pt on average).
pub const PAGE_WIDTH: usize = 68;

/// The width of a line of a LaTeX fragment's math (for `\input` into the
/// reader's document), in [`rendered_width`] glyphs: a default article's
/// 345 pt text holds 52 of 6.6 pt.
pub const FRAGMENT_WIDTH: usize = 50;

/// Break `align*` rows wider than `width` (in [`rendered_width`] glyphs) at
/// `+`/`−` signs and `\cdot` into continuation lines (`\\ &\quad …`, `\qquad`
/// inside parentheses), each as full as it can be: TeX reads lines of
/// bounded length and a page has a width. A sign outside every brace is cut
/// at, also inside `\left( … \right)` groups, which are closed by `\right.`
/// before the cut and reopened by `\left.` after it (a `\left` and its
/// `\right` must share a line). A left-hand side wider than a third of the
/// width (`q'' + K q` of a coupled series) gets a line of its own, `&lhs \\
/// &\qquad = …`, so that it does not narrow the block's other rows.
pub fn break_long_rows(doc: &str, width: usize) -> String {
    let width = width as f64;
    let wide = width / 3.0;
    let mut out = String::new();
    // the widest (not wide) left-hand side of each align* block: its column
    // is as wide for every row of the block
    let mut lhs = 0.0;
    for (k, line) in doc.lines().enumerate() {
        if line.starts_with("\\begin{align") {
            lhs = block_lhs(doc.lines().skip(k + 1), wide);
        }
        let Some(eq) = line.find("&=") else {
            out += line;
            out.push('\n');
            continue;
        };
        let (head, body) = (&line[..eq], &line[eq + 2..]);
        let head_width = rendered_width(head);
        if head_width > wide {
            out += &format!("&{} \\\\\n&\\qquad =", head.trim_end());
            break_body(body, width - lhs, 3.4 + 2.8, &mut out);
        } else if rendered_width(body) + 2.8 > width - lhs {
            out += head;
            out += "&=";
            break_body(body, width - lhs, 2.8, &mut out);
        } else {
            out += line;
        }
        out.push('\n');
    }
    out
}

/// The widest left-hand side (before `&=`) not wider than `wide` of the rows
/// up to `\end{align…}`.
fn block_lhs<'a>(lines: impl Iterator<Item = &'a str>, wide: f64) -> f64 {
    lines
        .take_while(|l| !l.starts_with("\\end{align"))
        .filter_map(|l| l.find("&=").map(|eq| rendered_width(&l[..eq])))
        .filter(|w| *w <= wide)
        .fold(0.0, f64::max)
}

/// A right-hand side broken into lines of at most `room` glyphs, the first
/// line `used` full already (greedy: each line takes pieces while they fit,
/// at least one). A continuation is indented by `\quad` (1.7 glyphs), or
/// `\qquad` (3.4) inside parentheses.
fn break_body(body: &str, room: f64, mut used: f64, out: &mut String) {
    let cuts = candidates(body);
    let bounds: Vec<usize> = std::iter::once(0)
        .chain(cuts.iter().map(|c| c.0))
        .chain(std::iter::once(body.len()))
        .collect();
    for (k, w) in bounds.windows(2).enumerate() {
        let piece = rendered_width(&body[w[0]..w[1]]);
        if k > 0 && used + piece > room {
            let open = cuts[k - 1].1;
            *out += &" \\right.".repeat(open);
            *out += if open > 0 {
                " \\\\\n&\\qquad"
            } else {
                " \\\\\n&\\quad"
            };
            *out += &" \\left.".repeat(open);
            used = if open > 0 { 3.4 } else { 1.7 };
        }
        *out += &body[w[0]..w[1]];
        used += piece;
    }
}

/// The rendered width (in glyphs) above which [`fraction`] takes a fraction
/// apart: a line holds 50 to 68, and a row can be broken inside
/// parentheses and at `\cdot`, not inside `\frac`.
pub const LONG_FRACTION: f64 = 40.0;

/// `num` over the product `den` in LaTeX, laid out so that a row can be
/// broken: `\frac{num}{den}` when both parts are short; a long product
/// below as several fractions, `\frac{1}{AB} \cdot \frac{1}{CD} \cdot num`;
/// a long numerator that holds parentheses beside its fraction,
/// `\frac{1}{den} (…)`; a leading minus sign stays in front.
///
/// ```
/// use pendula::symbolic::layout::fraction;
/// assert_eq!(fraction("a", &["b".into()]), "\\frac{a}{b}");
/// let long: String = (0..30).map(|k| format!(" + x_{{{k}}}")).collect();
/// let num = format!("-2 \\left(y{long}\\right)");
/// assert_eq!(fraction(&num, &["b".into()]), format!("-\\frac{{1}}{{b}} 2 \\left(y{long}\\right)"));
/// ```
pub fn fraction(num: &str, den: &[String]) -> String {
    let whole = den.join(" ");
    if den.is_empty() {
        return num.to_string();
    }
    let long = |t: &str| rendered_width(t) > LONG_FRACTION;
    let (sign, rest) = match num.strip_prefix('-') {
        Some(r) => ("-", r.trim_start()),
        None => ("", num),
    };
    // a sum at the top level of the numerator needs its parentheses beside
    let rest = if candidates(rest)
        .iter()
        .any(|c| c.1 == 0 && !rest[c.0..].starts_with(" \\cdot"))
    {
        format!("\\left({rest}\\right)")
    } else {
        rest.to_string()
    };
    if long(&whole) {
        let mut parts: Vec<String> = chunks(den, LONG_FRACTION)
            .into_iter()
            .map(|d| format!("\\frac{{1}}{{{d}}}"))
            .collect();
        if rest != "1" {
            parts.push(rest);
        }
        format!("{sign}{}", parts.join(" \\cdot "))
    } else if rest.contains("\\left(") && long(&rest) {
        format!("{sign}\\frac{{1}}{{{whole}}} {rest}")
    } else {
        format!("\\frac{{{num}}}{{{whole}}}")
    }
}

/// `factors` joined by spaces into groups of at most `width` glyphs each
/// (a factor wider than that alone), in order.
pub fn chunks(factors: &[String], width: f64) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut used = f64::INFINITY;
    for f in factors {
        let w = rendered_width(f);
        match out.last_mut() {
            Some(last) if used + w <= width => {
                *last += " ";
                *last += f;
                used += w;
            }
            _ => {
                out.push(f.clone());
                used = w;
            }
        }
    }
    out
}

/// The byte offsets of the ` + ` and ` - ` of `body` outside every brace,
/// each with the number of `\left` groups open there.
fn candidates(body: &str) -> Vec<(usize, usize)> {
    let bytes = body.as_bytes();
    let (mut braces, mut lefts): (i64, usize) = (0, 0);
    let mut cuts = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let rest = &body[i..];
        if rest.starts_with("\\left") {
            lefts += 1;
            i += 5;
            continue;
        }
        if rest.starts_with("\\right") {
            lefts = lefts.saturating_sub(1);
            i += 6;
            continue;
        }
        match bytes[i] {
            b'{' => braces += 1,
            b'}' => braces -= 1,
            b' ' if braces == 0
                && i > 0
                && (rest.starts_with(" + ")
                    || rest.starts_with(" - ")
                    || rest.starts_with(" \\cdot ")) =>
            {
                cuts.push((i, lefts))
            }
            _ => {}
        }
        i += 1;
    }
    cuts
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 40 terms `+ x_{k}` (3.5 glyphs each: 1.8 the sign, 0.7 the subscript):
    /// broken into lines that each take as many terms as fit in the room left
    /// by the block's widest left-hand side, and no line wider than it.
    #[test]
    fn rows_are_broken_into_full_lines_within_the_width() {
        let terms: String = (0..40).map(|k| format!(" + x_{{{}}}", k % 10)).collect();
        let doc = format!("\\begin{{align*}}\nyy &={terms} \\\\\nz &= 1\n\\end{{align*}}\n");
        let out = break_long_rows(&doc, 30);
        let lines: Vec<&str> = out.lines().filter(|l| l.contains("x_")).collect();
        // room 30 − 2 (the widest left-hand side, yy): the first line holds
        // (28 − 2.8)/3.5 = 7 terms, each continuation (28 − 1.7)/3.5 = 7
        let counts: Vec<usize> = lines.iter().map(|l| l.matches("x_").count()).collect();
        assert_eq!(counts, [7, 7, 7, 7, 7, 5], "{out}");
        for l in &lines {
            let body = l.split_once('&').unwrap().1;
            assert!(rendered_width(body) <= 28.0 + 1e-9, "{l}");
        }
        assert!(out.contains("z &= 1"));
    }

    /// A cut inside `\left( … \right)` closes and reopens the group and is
    /// indented more; a long product below a fraction is cut at its `\cdot`.
    #[test]
    fn cuts_inside_parentheses_close_and_reopen_them() {
        let terms: String = (0..12).map(|k| format!(" + a_{{{k}}}")).collect();
        let doc = format!("x &= \\left(b{terms}\\right) \\cdot \\frac{{1}}{{c}}\n");
        let out = break_long_rows(&doc, 20);
        let lines: Vec<&str> = out.lines().collect();
        assert!(lines.len() >= 3, "{out}");
        assert!(lines[0].ends_with("\\right. \\\\"), "{out}");
        assert!(lines[1].starts_with("&\\qquad \\left. +"), "{out}");
        assert!(out.contains("\\\\\n&\\quad \\cdot \\frac{1}{c}"), "{out}");
    }
}
