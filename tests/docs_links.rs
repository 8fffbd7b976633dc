//! The documentation holds together: every relative link and image in README.md and
//! docs/*.md points at a file or folder that exists, the README stays a front page (at
//! most 350 lines), it links every file of docs/, and each of those opens with a
//! paragraph saying what it holds (issue #36).

use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const README_MAX_LINES: usize = 350;

/// The Markdown link and image targets `](target)` of `text` with their 1-based line
/// numbers, outside fenced code blocks and inline code spans. A target written as
/// `<target>` loses its brackets, and a title after the target (`](x "title")`) is dropped.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    let mut fenced = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Inline code spans (between backticks) are not links: blank them out.
        let mut outside = String::with_capacity(line.len());
        for (k, part) in line.split('`').enumerate() {
            if k % 2 == 0 {
                outside.push_str(part);
            } else {
                outside.push_str(&" ".repeat(part.len() + 2));
            }
        }
        let mut rest = outside.as_str();
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(close) = after.find(')') else { break };
            let mut target = after[..close].trim();
            if let Some(inner) = target.strip_prefix('<').and_then(|t| t.split_once('>')) {
                target = inner.0;
            } else if let Some((path, _title)) = target.split_once(char::is_whitespace) {
                target = path;
            }
            found.push((i + 1, target.to_string()));
            rest = &after[close + 1..];
        }
    }
    found
}

/// A target that names a file or folder of this repository: not a URL (`scheme:`), not a
/// mail address, not a pure `#anchor`. Returns the path part, without any `#fragment`.
fn relative_path(target: &str) -> Option<&str> {
    let lower = target.to_ascii_lowercase();
    if target.is_empty()
        || target.starts_with('#')
        || lower.starts_with("http://")
        || lower.starts_with("https://")
        || lower.starts_with("mailto:")
    {
        return None;
    }
    let path = target.split('#').next().unwrap_or("");
    (!path.is_empty()).then_some(path)
}

/// Every relative target of `text`, written in the file `file`, that does not exist
/// relative to that file's folder, as "file:line: target" messages.
fn broken_links(file: &Path, text: &str) -> Vec<String> {
    let dir = file.parent().unwrap_or(Path::new("."));
    link_targets(text)
        .into_iter()
        .filter_map(|(line, target)| {
            let path = relative_path(&target)?;
            (!dir.join(path).exists()).then(|| format!("{}:{line}: `{target}` does not exist", file.display()))
        })
        .collect()
}

/// README.md and every docs/*.md, sorted.
fn documentation_files() -> Vec<PathBuf> {
    let mut files = vec![Path::new(ROOT).join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("a docs/ folder")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    assert!(!docs.is_empty(), "docs/ holds no .md file");
    files.extend(docs);
    files
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in documentation_files() {
        let text = read(&file);
        checked += link_targets(&text)
            .iter()
            .filter(|(_, t)| relative_path(t).is_some())
            .count();
        broken.extend(broken_links(&file, &text));
    }
    assert!(
        broken.is_empty(),
        "{} broken relative link(s):\n{}",
        broken.len(),
        broken.join("\n")
    );
    assert!(
        checked > 50,
        "only {checked} relative links found: is the parser still finding them?"
    );
}

#[test]
fn the_readme_is_a_front_page() {
    let readme = read(&Path::new(ROOT).join("README.md"));
    let lines = readme.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, more than {README_MAX_LINES}"
    );
    // Where to read more: every docs/ file is linked from the README.
    let targets: Vec<String> = link_targets(&readme)
        .into_iter()
        .filter_map(|(_, t)| relative_path(&t).map(str::to_string))
        .collect();
    for doc in documentation_files().into_iter().skip(1) {
        let name = format!("docs/{}", doc.file_name().unwrap().to_string_lossy());
        assert!(targets.contains(&name), "README.md does not link {name}");
    }
}

#[test]
fn every_docs_file_opens_with_what_it_holds() {
    for file in documentation_files().into_iter().skip(1) {
        let text = read(&file);
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let title = lines.next().unwrap_or("");
        assert!(
            title.starts_with("# "),
            "{}: the first line should be its `# ` title, is {title:?}",
            file.display()
        );
        let first = lines.next().unwrap_or("");
        let prose = first
            .chars()
            .next()
            .is_some_and(|c| !"#|-*`>![".contains(c) && !c.is_ascii_digit());
        assert!(
            prose,
            "{}: the title should be followed by a paragraph, not {first:?}",
            file.display()
        );
    }
}

#[test]
fn links_are_found_where_markdown_has_them_and_only_there() {
    let text = "see [a](a.md) and ![fig](img/x.png \"title\")\n\
                `not a [link](code.md)` but [b](<b c.md>) [c](c.md#part)\n\
                ```sh\n[d](fenced.md)\n```\n\
                [e](https://example.org) [f](#anchor) [g](mailto:x@y.z)\n";
    let targets = link_targets(text);
    assert_eq!(
        targets,
        [
            (1, "a.md".to_string()),
            (1, "img/x.png".to_string()),
            (2, "b c.md".to_string()),
            (2, "c.md#part".to_string()),
            (6, "https://example.org".to_string()),
            (6, "#anchor".to_string()),
            (6, "mailto:x@y.z".to_string()),
        ]
    );
    let relative: Vec<&str> = targets.iter().filter_map(|(_, t)| relative_path(t)).collect();
    assert_eq!(relative, ["a.md", "img/x.png", "b c.md", "c.md"]);
}

#[test]
fn a_broken_link_is_reported_with_its_file_line_and_target() {
    let dir = std::env::temp_dir().join(format!("bentofrac-docs-links-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    std::fs::write(dir.join("there.md"), "").unwrap();
    let file = dir.join("docs").join("page.md");
    let text = "# Page\n\nFine: [up](../there.md#top), [folder](../docs/), [web](https://x.org).\n\
                Broken: ![missing figure](../results/none/plot.png)\n";
    let broken = broken_links(&file, text);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(broken.len(), 1, "{broken:?}");
    let message = &broken[0];
    assert!(
        message.contains("page.md:4:") && message.contains("../results/none/plot.png"),
        "{message}"
    );
}
