"""Progress on stderr (articss.cli.progress): bars that redraw with the elapsed time, a line
for a step without fractions, silence without a terminal."""

import time

from articss.cli import progress


def test_progress_bar_redraws_with_elapsed_time_until_done(capsys, tty):
    bar = progress.progress_printer("work")
    bar(0.25)
    time.sleep(1.3)  # the bar ticks once a second on its own
    bar(1.0)
    err = capsys.readouterr().err
    frames = [f for f in err.split("\r") if f.startswith("work")]
    assert len(frames) >= 4 and "25.0%" in frames[-2] and "100.0%" in frames[-1]
    assert frames[-1].rstrip().endswith("s\x1b[K") and err.endswith("\n")
    assert progress._LIVE == []
    time.sleep(1.2)
    assert capsys.readouterr().err == ""  # closed: no more redraws


def test_working_shows_a_step_without_fractions_and_closes(capsys, tty):
    with progress.working("eigenvalues"):
        time.sleep(1.2)
    err = capsys.readouterr().err
    assert err.count("eigenvalues ...") >= 2 and err.endswith("\n")


def test_progress_is_silent_without_a_terminal(capsys, monkeypatch):
    monkeypatch.delenv("ARTICSS_PROGRESS", raising=False)
    assert progress.progress_printer("x") is None
    monkeypatch.setenv("ARTICSS_PROGRESS", "0")
    assert progress.progress_printer("x") is None
    with progress.working("y"):
        pass
    assert capsys.readouterr().err == ""


