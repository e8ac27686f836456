#!/usr/bin/env python3
"""Tests of scripts/check-layers.py on small crates written to a temporary folder.

Run: `python3 scripts/test_check_layers.py` (`make lint` and `make test` do).
"""

import importlib.util
import tempfile
import textwrap
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
SPEC = importlib.util.spec_from_file_location("check_layers", HERE / "check-layers.py")
check_layers = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(check_layers)

LIB = """\
//! A test crate.
//!
//! Layers, lowest first (checked):
//! 1. `low`: the bottom
//! 2. `mid`,
//!    `other`: the middle, over two lines (a name on the second)
//! 3. `top`: the top
pub mod low;
pub mod mid;
pub mod other;
pub mod top;
"""


def write_crate(root: Path, files: dict[str, str]) -> Path:
    for name, text in {"lib.rs": LIB, **files}.items():
        path = root / "src" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return root


CLEAN = {
    "low.rs": "//! Low.\npub struct Low;\n",
    "mid.rs": "//! Mid.\nuse crate::low::Low;\npub fn f(_: Low) {}\n",
    "other.rs": "//! Other.\npub fn g() { crate::mid::f(crate::low::Low) }\n",
    "top/mod.rs": """\
        //! Top, with children that use each other one way and their parent's frame.
        mod a;
        mod b;
        pub use b::Thing;
        pub struct Frame;
    """,
    "top/a.rs": "//! A.\nuse super::Thing;\nuse super::Frame;\npub fn h(_: Thing, _: Frame) {}\n",
    "top/b.rs": "//! B.\npub struct Thing;\n// crate::top::a::h is named in a comment only\n",
}


class CheckLayers(unittest.TestCase):
    def check(self, files: dict[str, str]) -> list[str]:
        with tempfile.TemporaryDirectory() as tmp:
            return check_layers.check(write_crate(Path(tmp), files))

    def test_a_crate_in_order_passes(self):
        self.assertEqual(self.check(CLEAN), [])

    def test_a_lower_layer_naming_a_higher_one_fails(self):
        files = dict(CLEAN, **{"low.rs": "//! Low.\npub struct Low;\nfn f() { crate::top::h(); }\n"})
        problems = self.check(files)
        self.assertTrue(any("a lower layer names a higher one" in p for p in problems), problems)
        self.assertTrue(any("low.rs:3" in p for p in problems), problems)

    def test_a_use_tree_is_read(self):
        files = dict(CLEAN, **{"low.rs": "//! Low.\nuse crate::{\n    mid::{f},\n};\npub struct Low;\n"})
        problems = self.check(files)
        self.assertTrue(any("`low` (layer 1) uses `crate::mid::f`" in p for p in problems), problems)

    def test_a_circle_within_one_layer_fails(self):
        files = dict(CLEAN, **{"mid.rs": "//! Mid.\nuse crate::other::g;\npub fn f(_: crate::low::Low) {}\n"})
        problems = self.check(files)
        self.assertTrue(any("modules in a circle: mid, other" in p for p in problems), problems)

    def test_a_circle_between_children_of_a_folder_fails(self):
        files = dict(CLEAN, **{"top/b.rs": "//! B.\npub struct Thing;\nfn k() { super::a::h; }\n"})
        problems = self.check(files)
        self.assertTrue(any("modules in a circle: top::a, top::b" in p for p in problems), problems)

    def test_a_re_export_through_the_parent_is_followed(self):
        # a uses super::Thing, which is b's: a depends on b. b naming a closes a circle.
        files = dict(CLEAN, **{"top/b.rs": "//! B.\nuse super::a::h;\npub struct Thing;\n"})
        problems = self.check(files)
        self.assertTrue(any("top::a, top::b" in p for p in problems), problems)

    def test_a_module_in_no_layer_fails(self):
        files = dict(CLEAN, **{"lib.rs": LIB + "pub mod extra;\n", "extra.rs": "//! Extra.\n"})
        problems = self.check(files)
        self.assertTrue(any("`extra` is in no layer" in p for p in problems), problems)

    def test_strings_and_comments_are_not_read(self):
        files = dict(
            CLEAN,
            **{"low.rs": '//! Low.\npub struct Low;\nconst S: &str = "crate::top::h";\n/* crate::top */\n'},
        )
        self.assertEqual(self.check(files), [])


if __name__ == "__main__":
    unittest.main()
