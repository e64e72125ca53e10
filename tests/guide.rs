//! The user guide (`docs/`, an mdBook) and the Markdown around it: every
//! relative link and image resolves (files and `#anchors`), the summary
//! lists every chapter, the scenario-key chapter is `trackdyn schema
//! --markdown`'s output, the shell blocks marked `runnable` run as written,
//! and the book builds with mdBook (when it is installed; CI requires it).
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every Markdown file of the guide, with the README and ARCHITECTURE.md.
fn markdown_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut out = vec![root().join("README.md"), root().join("ARCHITECTURE.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// The text outside fenced code blocks and inline code spans.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            } else if !in_code {
                out.push(c);
            }
        }
        out.push('\n');
    }
    out
}

/// `[text](target)` and `![alt](target)` targets.
fn links(text: &str) -> Vec<String> {
    let p = prose(text);
    let b = p.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b']' && b[i + 1] == b'(' {
            if let Some(end) = p[i + 2..].find(')') {
                let t = p[i + 2..i + 2 + end].trim();
                if !t.is_empty() && !t.contains(' ') {
                    out.push(t.to_string());
                }
                i += 2 + end;
                continue;
            }
        }
        i += 1;
    }
    out
}

/// The anchor a heading gets (GitHub's and mdBook's rule: lower case,
/// punctuation but `-` and `_` dropped, spaces to `-`).
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.insert(slug(line.trim_start_matches('#').replace('`', "").as_str()));
        }
    }
    out
}

#[test]
fn every_link_and_image_resolves() {
    let mut broken = Vec::new();
    let mut count = 0;
    for file in markdown_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let dir = file.parent().unwrap();
        for target in links(&text) {
            if target.starts_with("http://")
                || target.starts_with("https://")
                || target.starts_with("mailto:")
            {
                continue;
            }
            count += 1;
            let (path, anchor) = match target.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (target.as_str(), None),
            };
            let resolved = if path.is_empty() {
                file.clone()
            } else {
                dir.join(path)
            };
            if !resolved.exists() {
                broken.push(format!("{}: {target} (no file)", file.display()));
                continue;
            }
            if let Some(a) = anchor {
                if resolved.extension().is_some_and(|x| x == "md") {
                    let t = std::fs::read_to_string(&resolved).unwrap();
                    if !anchors(&t).contains(a) {
                        broken.push(format!("{}: {target} (no heading #{a})", file.display()));
                    }
                }
            }
        }
    }
    eprintln!("{count} relative links checked");
    assert!(count > 50, "{count}");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_summary_lists_every_chapter() {
    let docs = root().join("docs");
    let summary = std::fs::read_to_string(docs.join("SUMMARY.md")).unwrap();
    let listed: BTreeSet<PathBuf> = links(&summary).iter().map(|l| docs.join(l)).collect();
    for l in &listed {
        assert!(
            l.is_file(),
            "SUMMARY.md lists {} which does not exist",
            l.display()
        );
    }
    for f in markdown_files() {
        if f.starts_with(&docs) && f != docs.join("SUMMARY.md") {
            assert!(listed.contains(&f), "{} is not in SUMMARY.md", f.display());
        }
    }
}

#[test]
fn the_key_chapter_is_the_schema_output() {
    let chapter = std::fs::read_to_string(root().join("docs/scenarios/keys.md")).unwrap();
    assert!(
        chapter == trackdyn::scenario::keys::markdown(),
        "docs/scenarios/keys.md differs from `trackdyn schema --markdown`: regenerate it with\n  trackdyn schema --markdown > docs/scenarios/keys.md"
    );
    // And every key of the listing is in it.
    for k in trackdyn::scenario::keys::keys() {
        assert!(
            chapter.contains(&format!("`{}`", k.path.replace('|', "\\|"))),
            "{}",
            k.path
        );
    }
}

/// The blocks of a file whose info string has `runnable`.
fn runnable_blocks(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        let t = line.trim_start();
        if let Some(info) = t.strip_prefix("```") {
            match current.take() {
                Some(block) => out.push(block),
                None if info.split([' ', ',']).any(|w| w == "runnable") => {
                    current = Some(String::new())
                }
                None => current = None,
            }
            if info.is_empty() || current.is_none() {
                // a closing fence, or a block that is not runnable: skip
                // to its end (handled by the `current` state above).
            }
            continue;
        }
        if let Some(b) = current.as_mut() {
            b.push_str(line);
            b.push('\n');
        }
    }
    out
}

#[test]
fn the_runnable_commands_of_the_guide_run() {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_trackdyn"));
    let tools = std::env::temp_dir().join(format!("trackdyn-guide-bin-{}", std::process::id()));
    std::fs::create_dir_all(&tools).unwrap();
    let link = tools.join("trackdyn");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&bin, &link).unwrap();
    let path = format!(
        "{}:{}",
        tools.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    for file in markdown_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        let blocks = runnable_blocks(&text);
        if blocks.is_empty() {
            continue;
        }
        // One working directory per chapter (its blocks may build on each
        // other), holding the repository's analyses/ as a user's clone does.
        let name = file
            .strip_prefix(root())
            .unwrap()
            .display()
            .to_string()
            .replace('/', "-");
        let work =
            std::env::temp_dir().join(format!("trackdyn-guide-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&work);
        std::fs::create_dir_all(&work).unwrap();
        std::os::unix::fs::symlink(root().join("analyses"), work.join("analyses")).unwrap();
        for block in blocks {
            let out = Command::new("bash")
                .args(["-e", "-o", "pipefail", "-c", &block])
                .current_dir(&work)
                .env("PATH", &path)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}: the block\n{block}failed:\n{}{}",
                file.display(),
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
        let _ = std::fs::remove_dir_all(&work);
    }
    let _ = std::fs::remove_dir_all(&tools);
    eprintln!("{ran} runnable blocks ran");
    assert!(ran >= 10, "{ran}");
}

#[test]
fn the_book_builds() {
    let mdbook = std::env::var("TRACKDYN_MDBOOK").unwrap_or_else(|_| "mdbook".into());
    let available = Command::new(&mdbook)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !available {
        assert!(
            std::env::var("TRACKDYN_REQUIRE_MDBOOK").is_err(),
            "TRACKDYN_REQUIRE_MDBOOK is set but `{mdbook}` does not run (cargo install mdbook)"
        );
        eprintln!("mdbook not found: the book build is skipped (CI requires it)");
        return;
    }
    let out_dir = std::env::temp_dir().join(format!("trackdyn-book-{}", std::process::id()));
    let out = Command::new(&mdbook)
        .args(["build", "docs", "--dest-dir"])
        .arg(&out_dir)
        .current_dir(root())
        .output()
        .unwrap();
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "mdbook build failed:\n{log}");
    assert!(
        !log.contains("WARN") && !log.contains("ERROR"),
        "mdbook warned:\n{log}"
    );
    for page in [
        "index.html",
        "tasks/spectra.html",
        "scenarios/keys.html",
        "validation/report.html",
    ] {
        assert!(out_dir.join(page).is_file(), "{page} not built");
    }
    let _ = std::fs::remove_dir_all(&out_dir);
}
