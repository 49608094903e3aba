"""The documentation site: the CLI reference is current, the nav lists every page, and the
mkdocs hook maps links that leave docs/ to copies in the site. (`make test` builds the site
with ``mkdocs build --strict``, which checks every link and anchor.)"""
import argparse
from pathlib import Path

import pytest
import yaml

from experiments import cli_reference

ROOT = Path(__file__).resolve().parents[1]


def test_cli_reference_is_current():
    assert cli_reference.PAGE.read_text() == cli_reference.markdown(), \
        "regenerate with: .venv/bin/python -m experiments.cli_reference"


def test_cli_reference_lists_every_subcommand_and_option():
    text = cli_reference.PAGE.read_text()
    for name, _, parser in cli_reference._subcommands(cli_reference.build_parser()):
        assert f"## `mpf {name}`" in text
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            for option in action.option_strings:
                assert f"`{option}" in text or f", {option}" in text, (name, option)


class _Loader(yaml.SafeLoader):
    """mkdocs.yml's ``!!python/...`` tags read as None."""


_Loader.add_multi_constructor("tag:yaml.org,2002:python/", lambda loader, suffix, node: None)


def _nav_pages(nav) -> list[str]:
    if isinstance(nav, str):
        return [nav]
    if isinstance(nav, list):
        return [page for item in nav for page in _nav_pages(item)]
    return [page for value in nav.values() for page in _nav_pages(value)]


def test_nav_lists_every_page_once():
    config = yaml.load((ROOT / "mkdocs.yml").read_text(), Loader=_Loader)
    nav = _nav_pages(config["nav"])
    pages = sorted(p.name for p in (ROOT / "docs").glob("*.md"))
    assert sorted(set(nav) - {"index.md"}) == pages  # index.md is README.md (the hook)
    assert len(nav) == len(set(nav))
    assert config["theme"]["name"] == "material" and config["strict"] is True


def test_hook_maps_links_outside_docs_to_copies():
    hooks = pytest.importorskip("experiments.mkdocs_hooks")
    assert hooks._outside("paper_results.md", "../experiments/results/paper/x.png") == "experiments/results/paper/x.png"
    assert hooks._outside("paper_results.md", "images/x.png") is None
    assert hooks._outside("paper_results.md", "https://example.org/a.png") is None
    assert hooks._from_readme("docs/install.md") == "install.md"
    assert hooks._from_readme("LICENSE") == "../LICENSE"
    assert hooks._from_readme("https://github.com/MedlarTea/MPF_GRR_SLT") == "https://github.com/MedlarTea/MPF_GRR_SLT"


def test_hook_starts_lists_as_github_does():
    hooks = pytest.importorskip("experiments.mkdocs_hooks")
    text = "A paragraph:\n- one\n  more\n- two\n\n```\nx\n- not a list\n```\n1. first\n"
    assert hooks.separate_lists(text) == "A paragraph:\n\n- one\n  more\n- two\n\n```\nx\n- not a list\n```\n\n1. first\n"


def test_hook_points_readme_links_at_the_home_page():
    hooks = pytest.importorskip("experiments.mkdocs_hooks")

    class Page:
        class file:
            src_uri = "cli.md"

    out = hooks.on_page_markdown("[home](../README.md) [png](../experiments/a.png#x)", Page, None, None)
    assert out == "[home](index.md) [png](_repo/experiments/a.png#x)"
