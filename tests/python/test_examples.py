"""The examples run: the script and the notebook's code cells, on a short version of the
study (2 s per case instead of 30 s), checking that they produce their tables and figure."""
import json
import os
import subprocess
import sys

SOURCE = os.environ.get("FORMATION_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(SOURCE, "examples")


def test_the_disturbance_study_script_draws_its_figure(tmp_path):
    result = subprocess.run([sys.executable, os.path.join(EXAMPLES, "disturbance_study.py"),
                             "--duration", "2", "--out", str(tmp_path / "study")],
                            capture_output=True, text=True, env=os.environ)
    assert result.returncode == 0, result.stderr
    assert "40 runs" in result.stdout and "bullet:" in result.stdout
    assert (tmp_path / "study" / "success.png").stat().st_size > 10_000


def test_the_notebooks_code_cells_run_in_order(tmp_path):
    notebook = json.load(open(os.path.join(EXAMPLES, "disturbance_study.ipynb")))
    code = "\n".join("".join(cell["source"]) for cell in notebook["cells"]
                     if cell["cell_type"] == "code")
    assert "DURATION = None" in code
    # As a short study, into the test's own directory instead of runs/.
    code = code.replace("DURATION = None", "DURATION = 2")
    out_line = 'OUT = os.path.join(ROOT, "runs", "disturbance_notebook")'
    assert out_line in code
    code = code.replace(out_line, f"OUT = {str(tmp_path / 'nb')!r}")
    code = "import matplotlib\nmatplotlib.use('Agg')\n" + code
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env=os.environ, cwd=EXAMPLES)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "nb" / "success.png").stat().st_size > 10_000
