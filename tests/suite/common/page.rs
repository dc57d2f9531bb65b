//! Reading a results folder's report.html as a person's browser would (an HTML5 parser).
#![allow(dead_code)]

use scraper::{Html, Selector};
use std::path::Path;

/// The parsed report.html of `dir`.
pub fn read(dir: &Path) -> Html {
    let text = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    Html::parse_document(&text)
}

fn sel(s: &str) -> Selector {
    Selector::parse(s).unwrap()
}

/// The text of the first element matching `css`.
pub fn text(page: &Html, css: &str) -> String {
    page.select(&sel(css))
        .next()
        .unwrap_or_else(|| panic!("no {css} on the page"))
        .text()
        .collect::<String>()
}

/// The class attribute of the first element matching `css`.
pub fn class(page: &Html, css: &str) -> String {
    let e = page.select(&sel(css)).next().expect(css);
    e.value().attr("class").unwrap_or_default().to_string()
}

/// The body rows of table `id`, as cell texts.
pub fn rows(page: &Html, id: &str) -> Vec<Vec<String>> {
    page.select(&sel(&format!("table#{id} tbody tr")))
        .map(|tr| {
            tr.select(&sel("td"))
                .map(|td| td.text().collect::<String>())
                .collect()
        })
        .collect()
}

/// The value of the fact `key` (a `td[data-key]`).
pub fn fact(page: &Html, key: &str) -> String {
    text(page, &format!("td[data-key=\"{key}\"]"))
}

/// The figures' ids (their SVG files), each holding an inline svg element.
pub fn figures(page: &Html) -> Vec<String> {
    page.select(&sel("figure"))
        .map(|f| {
            assert!(
                f.select(&sel("svg")).next().is_some(),
                "a figure without its svg"
            );
            f.value().attr("id").unwrap_or_default().to_string()
        })
        .collect()
}

/// Every link's target; each must be the plain name of a file in `dir` (no folder, no
/// scheme), and the page must load nothing from elsewhere (no script, no external source).
pub fn links_resolve(page: &Html, dir: &Path) -> Vec<String> {
    let links: Vec<String> = page
        .select(&sel("a[href]"))
        .map(|a| a.value().attr("href").unwrap_or_default().to_string())
        .collect();
    for l in &links {
        let plain = !l.is_empty() && !l.contains(['/', '\\', ':']) && l != "." && l != "..";
        assert!(plain, "link {l} is not a file name of the folder");
        assert!(
            dir.join(l).is_file(),
            "link {l} names no file in {}",
            dir.display()
        );
    }
    assert!(
        page.select(&sel("script")).next().is_none(),
        "the page runs a script"
    );
    let external: Vec<String> = page
        .select(&sel("[src], link[href]"))
        .map(|e| {
            let v = e.value();
            v.attr("src")
                .or(v.attr("href"))
                .unwrap_or_default()
                .to_string()
        })
        .collect();
    assert!(external.is_empty(), "the page loads {external:?}");
    links
}

/// Whether `shown` (a number as the page prints it) is `value` to within half a unit of its
/// last printed digit (its decimals, or its mantissa's for 1.234e-4).
pub fn shows(shown: &str, value: f64) -> bool {
    let shown = shown.trim();
    let Ok(x) = shown.parse::<f64>() else {
        return false;
    };
    let (mantissa, exp) = match shown.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (shown, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    (x - value).abs() <= 0.5 * 10f64.powi(exp - decimals) * (1.0 + 1e-9)
}
