"""Every option of every ``sgkit`` subcommand: a bad value is exit 2 and one line on stderr
naming the option (sgkit.options.Parser), and the option rules the README states."""

from __future__ import annotations

import argparse
import json
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from sgkit.cli import build_parser, main, train_parser
from sgkit.options import megabytes, output_file, output_folder, positive_float, positive_int
from sgkit.paths import shipped_model

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = str(ROOT / "sgkit" / "data" / "blocks" / "domain.pddl")
DEMO = str(ROOT / "sgkit" / "data" / "blocks" / "demo.pddl")
UNWRITABLE = "/proc/sgkit-no-such-dir/out"          # no one may create folders in /proc
PASSTHROUGH = {("train",): train_parser}


def commands(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    """(argv prefix, parser) for every leaf subcommand, the passthrough ones included."""
    subparsers = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subparsers:
        yield path, PASSTHROUGH.get(path, lambda: parser)()
        return
    for name, child in subparsers[0].choices.items():
        yield from commands(child, path + (name,))


def bad_value(action: argparse.Action) -> list[str] | None:
    """Arguments that give ``action`` a value it must refuse (None: it takes any text)."""
    option = action.option_strings[0]
    if action.nargs == 0:
        return [f"{option}=yes"]                    # a flag given a value
    if action.choices:
        return [option, "no-such-choice"]
    if action.type in (positive_int, positive_float, megabytes):
        return [option, "0"]
    if action.type in (int, float):
        return [option, "many"]
    if action.type in (output_file, output_folder):
        return [option, UNWRITABLE]
    return [option]                                 # the value left out


def cases():
    for path, parser in commands(build_parser()):
        positionals = ["x" for a in parser._actions if not a.option_strings]
        for action in parser._actions:
            if action.option_strings and action.dest != "help":
                argv = bad_value(action)
                yield pytest.param(list(path) + positionals + argv, action.option_strings[0],
                                   id=" ".join(path) + " " + action.option_strings[0])


def run(capsys, argv: list[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as stop:                      # the bench parsers exit themselves
        code = stop.code
    return code, capsys.readouterr().err


@pytest.mark.parametrize("argv, option", list(cases()))
def test_every_bad_option_is_one_line_naming_it(capsys, argv, option):
    code, err = run(capsys, argv)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert option in lines[0] and "usage:" not in err and "Traceback" not in err


def test_the_walk_reaches_every_subcommand():
    reached = {" ".join(path) for path, _ in commands(build_parser())}
    assert {"plan", "validate", "check", "sgplan generate", "house generate", "prune",
            "train", "bench run", "bench report"} <= reached


@pytest.mark.parametrize("argv", [["bench", "--help"], ["bench", "run", "--help"],
                                  ["sgplan", "--help"], ["train", "--help"]])
def test_help_of_every_command_group_exits_0(capsys, argv):
    try:
        code = main(argv)
    except SystemExit as stop:
        code = stop.code
    assert code == 0 and "usage:" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["bench"], ["bench", "walk"], ["sgplan"], ["blocks", "x"]])
def test_a_command_group_without_a_command_of_its_own_is_one_line(capsys, argv):
    code, err = run(capsys, argv)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "COMMAND" in err, err
    assert f"see sgkit {argv[0]} --help" in err


def test_bench_run_records_its_options_in_the_store(tmp_path):
    """``bench run`` is a subcommand of the one parser, and still says in its store how it
    was run (so that a rerun can be told apart from another experiment)."""
    from sgkit.domains.sgplan import write_tasks

    write_tasks(tmp_path / "tasks", 0, 1, 1)
    argv = ["--out", str(tmp_path / "s.jsonl"), "--tasks", str(tmp_path / "tasks"),
            "--planners", "classic", "--limit", "1", "--task-type", "LoiL", "--quiet"]
    assert main(["bench", "run", *argv]) == 0
    session = json.loads((tmp_path / "s.jsonl").read_text().splitlines()[0])
    assert session["command"] == shlex.join(["sgkit", "bench", "run", *argv])


@pytest.mark.parametrize("limit", [["--timeout", "-1"], ["--timeout", "0"],
                                   ["--node-limit", "-5"], ["--node-limit", "0"]])
def test_a_limit_that_cannot_be_met_is_bad_input(capsys, limit):
    code, err = run(capsys, ["plan", DOMAIN, DEMO, *limit])
    assert code == 2 and limit[0] in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("options", [["--mode", "top-k"], ["--k", "5"],
                                     ["--model", "x.pt"], ["--gamma", "0.5"]])
def test_guided_options_without_guidance_are_refused(capsys, options):
    code, err = run(capsys, ["plan", DOMAIN, DEMO, *options])
    assert code == 2 and f"argument {options[0]}: needs --guidance" in err


def test_knn_refuses_a_model_it_would_not_use(capsys):
    code, err = run(capsys, ["plan", DOMAIN, DEMO, "--guidance", "knn", "--model", "x.pt"])
    assert code == 2 and "--model: is not used by --guidance knn" in err


def test_a_gat_checkpoint_is_not_run_as_gnn(capsys):
    gat = shipped_model("gat-blocks-b")
    code, err = run(capsys, ["plan", DOMAIN, DEMO, "--guidance", "gnn", "--model", str(gat)])
    assert code == 2 and "a 'gat' checkpoint, not 'gnn' (use --guidance gat)" in err


def test_every_out_creates_its_folder(tmp_path):
    assert output_file(str(tmp_path / "a" / "b" / "x.pt")) == tmp_path / "a" / "b" / "x.pt"
    assert (tmp_path / "a" / "b").is_dir() and not (tmp_path / "a" / "b" / "x.pt").exists()
    assert output_folder(str(tmp_path / "c" / "d")).is_dir()
    with pytest.raises(argparse.ArgumentTypeError, match="cannot create folder"):
        output_file(UNWRITABLE)


def test_prune_writes_into_a_new_folder(capsys, tmp_path):
    from sgkit.domains.sgplan import write_tasks

    spec = write_tasks(tmp_path / "tasks", 0, 1, 1)[0]
    out = tmp_path / "new" / "pruned.pddl"
    code, _ = run(capsys, ["prune", str(tmp_path / "tasks" / "domain.pddl"),
                           str(tmp_path / "tasks" / spec.problem_file), "--out", str(out)])
    assert code == 0 and out.is_file()


def test_an_unwritable_out_is_one_line_without_errno(capsys):
    code, err = run(capsys, ["sgplan", "generate", "--out", "/proc/nc-x"])
    assert code == 2 and "[Errno" not in err and len(err.strip().splitlines()) == 1
    assert "cannot create folder /proc/nc-x: No such file or directory" in err


def test_a_closed_pipe_ends_quietly():
    """``sgkit check ... | head -c 10``: the reader has gone; no message, no traceback."""
    child = subprocess.Popen([sys.executable, "-m", "sgkit.cli", "check", DOMAIN],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    child.stdout.close()                             # every write to stdout now fails
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 141 and err == ""    # 141: as a tool ended by SIGPIPE


# --- progress lines ---------------------------------------------------------------------------

def test_progress_to_a_file_is_a_line_every_period(monkeypatch, tmp_path):
    """With stderr not a terminal, no '\\r'-joined line: one line per PERIOD seconds."""
    import io

    from sgkit import progress as module

    clock = iter(range(0, 10_000, 1))            # each tqdm clock reading: one more second
    monkeypatch.setattr("tqdm.std.time", lambda: float(next(clock)))
    log = io.StringIO()
    bar = module.progress(total=100, desc="work", file=log)
    for _ in range(100):
        bar.update()
    bar.close()
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue() and 5 <= len(lines) <= 40
    assert lines[-1].startswith("work: 100%")


def test_training_that_stops_early_ends_its_bar_and_says_why(capsys):
    """A loss that never improves: training stops after ``patience`` epochs, and the bar
    ends at 100% of the epochs run (not at 3%, which looks like a crash)."""
    import torch

    from sgkit.learning.scorer import TrainConfig, fit

    network = torch.nn.Linear(1, 1)
    history = fit(network, [0, 1], [], lambda group: None,
                  lambda net, batch: (net.weight * 0).sum() + 1.0,
                  TrainConfig(epochs=100, patience=2), "training")
    assert len(history) == 3
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert "100%" in last and "3/3" in last
    assert "stopped early: no better loss in 2 epochs; kept epoch 1" in last


def test_blocks_generate_writes_a_suite_sgkit_train_reads(capsys, tmp_path):
    from sgkit.learning.suites import blocks_suite, load_folder

    code, _ = run(capsys, ["blocks", "generate", "--suite", "b", "--out", str(tmp_path / "b")])
    assert code == 0
    domain, train = load_folder(tmp_path / "b" / "train", tmp_path / "b" / "domain.pddl")
    suite = blocks_suite("b")
    assert [len(p.objects) for p in train] == [len(p.objects) for p in suite.train]
    assert len(list((tmp_path / "b" / "test").glob("problem*.pddl"))) == len(suite.test)
