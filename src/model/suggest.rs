//! The declared name a misspelt one most likely meant.

use std::collections::BTreeSet;

/// The allowed name nearest to `s`: the same but for case (`L` for `l`), or,
/// for names of three letters or more, one edit away (a letter changed,
/// added or dropped, two swapped: `omgea` for `omega`).
pub(super) fn nearest<'a>(s: &str, allowed: &'a BTreeSet<String>) -> Option<&'a String> {
    let lower = s.to_lowercase();
    allowed
        .iter()
        .filter(|a| !a.ends_with("_t") && !a.ends_with("_tt"))
        .map(|a| {
            let d = match a.to_lowercase() == lower {
                true => 0,
                false => edits(&lower, &a.to_lowercase()),
            };
            (d, a)
        })
        // one edit turns any one- or two-letter name into many others
        .filter(|(d, _)| *d == 0 || (*d == 1 && lower.chars().count() > 2))
        .min()
        .map(|(_, a)| a)
}

/// The optimal-string-alignment distance between `a` and `b`.
fn edits(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::nearest;
    use std::collections::BTreeSet;

    #[test]
    fn case_and_one_edit_find_the_name_meant_and_short_names_guess_only_case() {
        let allowed: BTreeSet<String> = ["l", "m", "g", "omega", "theta"].map(String::from).into();
        assert_eq!(nearest("L", &allowed).map(String::as_str), Some("l"));
        assert_eq!(
            nearest("omgea", &allowed).map(String::as_str),
            Some("omega")
        );
        assert_eq!(nearest("thet", &allowed).map(String::as_str), Some("theta"));
        // k is one edit from l, m and g alike: no guess
        assert_eq!(nearest("k", &allowed), None);
        assert_eq!(nearest("alpha", &allowed), None);
    }
}
