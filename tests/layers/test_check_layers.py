"""The layer check itself: it passes a tree that follows its table and fails one that does not."""
import pathlib
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import check_layers  # noqa: E402

TABLE = """
| folder | library | what | may include |
| --- | --- | --- | --- |
| `src/core/` | edbd_core | the engine | core |
| `src/io/` | edbd_io | files | core, io |
"""


class LayerCheck(unittest.TestCase):
    def tree(self, files):
        root = pathlib.Path(tempfile.mkdtemp(prefix="edbd_layers_"))
        self.addCleanup(shutil.rmtree, root)
        for name, text in files.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        return root

    def test_table_of_the_real_document(self):
        doc = pathlib.Path(__file__).parents[2] / "docs" / "architecture.md"
        table = check_layers.layer_table(doc.read_text())
        self.assertEqual(table["core"], {"base", "core"})
        self.assertNotIn("analysis", table["io"])
        self.assertNotIn("io", table["analysis"])

    def test_good_tree_passes(self):
        src = self.tree({"core/a.hpp": '#include <vector>\n#include "core/b.hpp"\n',
                    "io/f.cpp": '#include "io/f.hpp"\n#include "core/a.hpp"\n'})
        self.assertEqual(check_layers.violations(src, check_layers.layer_table(TABLE)), [])

    def test_upward_include_fails(self):
        src = self.tree({"core/a.cpp": '#include "core/a.hpp"\n  #  include "io/f.hpp"\n', "io/f.hpp": ""})
        found = check_layers.violations(src, check_layers.layer_table(TABLE))
        self.assertEqual(len(found), 1)
        self.assertIn('a.cpp:2: src/core/ may not include "io/f.hpp"', found[0])

    def test_unknown_folder_and_bare_include_fail(self):
        src = self.tree({"core/a.cpp": '#include "helper.hpp"\n', "gui/w.cpp": ""})
        found = check_layers.violations(src, check_layers.layer_table(TABLE))
        self.assertEqual(len(found), 2)
        self.assertTrue(any("no row for src/gui/" in v for v in found))
        self.assertTrue(any('"helper.hpp" names no folder' in v for v in found))

    def test_main_exit_status(self):
        doc = self.tree({"architecture.md": TABLE}) / "architecture.md"
        good = self.tree({"core/a.hpp": '#include "core/b.hpp"\n'})
        bad = self.tree({"core/a.hpp": '#include "io/b.hpp"\n', "io/b.hpp": ""})
        self.assertEqual(check_layers.main(["check", str(doc), str(good)]), 0)
        self.assertEqual(check_layers.main(["check", str(doc), str(bad)]), 1)


if __name__ == "__main__":
    unittest.main()
