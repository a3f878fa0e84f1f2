//! The declared name a misspelt one most likely meant.

use std::collections::BTreeSet;

/// The allowed name nearest to `s`: the same but for case (`L` for `l`), or,
/// for names of three letters or more, one edit away (a letter changed,
/// added or dropped, two swapped: `omgea` for `omega`; the optimal string
/// alignment distance).
pub(super) fn nearest<'a>(s: &str, allowed: &'a BTreeSet<String>) -> Option<&'a String> {
    let lower = s.to_lowercase();
    allowed
        .iter()
        .filter(|a| !a.ends_with("_t") && !a.ends_with("_tt"))
        .map(|a| {
            let d = match a.to_lowercase() == lower {
                true => 0,
                false => strsim::osa_distance(&lower, &a.to_lowercase()),
            };
            (d, a)
        })
        // one edit turns any one- or two-letter name into many others
        .filter(|(d, _)| *d == 0 || (*d == 1 && lower.chars().count() > 2))
        .min()
        .map(|(_, a)| a)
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
