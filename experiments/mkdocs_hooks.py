"""mkdocs hooks (``hooks:`` in mkdocs.yml): the site's home page is README.md, links from
the pages to repository files outside ``docs/`` keep working, and lists render as on GitHub.

The pages link to repository files by relative path (``../experiments/results/paper/
precision_curves.png``), which is what GitHub's view of ``docs/`` resolves. mkdocs serves
only ``docs/``, so at build time each such target is copied into the site under
``_repo/`` and the link is rewritten to the copy. A target that does not exist stops the
build (also without ``--strict``); the sources keep their relative links, so the README's
and GitHub's views stay right and nothing is copied into ``docs/`` by hand.
"""
import posixpath
import re
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

COPIES = "_repo"
"""Where in the site the repository files the pages link to are copied."""
LINK = re.compile(r"(\]\()([^)\s#]+)((?:#[^)\s]*)?(?:\s+\"[^\"]*\")?\))")
"""A Markdown inline link or image: ``](target#anchor "title")``."""
ITEM = re.compile(r"^(?:[-*+]|\d+\.) ")
"""The first line of a list item."""


def _repo(config) -> Path:
    return Path(config.config_file_path).resolve().parent


def _is_url(target: str) -> bool:
    """A URL (``https:``, ``mailto:``) or a site-absolute path."""
    return bool(re.match(r"^[a-z][a-z0-9+.-]*:", target)) or target.startswith("/")


def _outside(src_uri: str, target: str) -> str | None:
    """The repository path of ``target`` (a link on page ``src_uri``) if it leaves the
    docs folder, else None."""
    if _is_url(target):
        return None
    joined = posixpath.normpath(posixpath.join("docs", posixpath.dirname(src_uri), target))
    return None if joined.startswith("docs/") else joined


def _from_readme(target: str) -> str:
    """``target``, a link of README.md (relative to the repository), relative to docs/."""
    if _is_url(target):
        return target
    return target[len("docs/"):] if target.startswith("docs/") else "../" + target


class _Copy(File):
    """A repository file copied into the site as it is (a Markdown file too, unrendered)."""

    def is_documentation_page(self) -> bool:
        return False


def on_files(files: Files, config) -> Files:
    """Add README.md as the home page (index.md) and a copy of every repository file a
    page links to outside ``docs/``."""
    repo = _repo(config)
    readme = (repo / "README.md").read_text()
    readme = LINK.sub(lambda m: m[1] + _from_readme(m[2]) + m[3], readme)
    if files.get_file_from_path("index.md") is None:
        files.append(File.generated(config, "index.md", content=readme))
    pages = [(f.src_uri, f.content_string) for f in files if f.is_documentation_page()]
    for src_uri, text in pages:
        for match in LINK.finditer(text):
            path = _outside(src_uri, match[2])
            if path is None or path == "README.md":
                continue
            source = repo / path
            if path.startswith("../") or not source.is_file():
                raise PluginError(f"{src_uri}: link to {match[2]}: no such file in the repository")
            if files.get_file_from_path(f"{COPIES}/{path}") is None:
                copy = _Copy(f"{COPIES}/{path}", src_dir=None, dest_dir=config.site_dir,
                             use_directory_urls=config.use_directory_urls)
                copy.abs_src_path = str(source)
                files.append(copy)
    return files


def separate_lists(markdown: str) -> str:
    """``markdown`` with a blank line before each list that starts right under a paragraph
    line: GitHub starts a list there, Python-Markdown would run it into the paragraph."""
    out: list[str] = []
    fenced = in_list = False
    for line in markdown.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced:
            if not line.strip():
                in_list = False
            elif ITEM.match(line):
                if not in_list and out and out[-1].strip():
                    out.append("")
                in_list = True
        out.append(line)
    return "\n".join(out)


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Point each link to a repository file outside ``docs/`` at its copy in the site, and
    start lists as GitHub does."""
    here = posixpath.dirname(page.file.src_uri) or "."

    def repoint(m: re.Match) -> str:
        path = _outside(page.file.src_uri, m[2])
        if path is None:
            return m[0]
        target = "index.md" if path == "README.md" else f"{COPIES}/{path}"  # the home page is README.md
        return m[1] + posixpath.relpath(target, here) + m[3]

    return separate_lists(LINK.sub(repoint, markdown))
