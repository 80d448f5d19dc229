"""The evolution's console progress: a bar redrawn in place on a terminal, a line per quarter of a
generation in a log."""
import io

from tailwalker.evolve.progress import ConsoleProgress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_a_line_per_quarter_and_whole_lines():
    log = io.StringIO()
    p = ConsoleProgress(log)
    assert p.bar is False
    p.line("evolve run: header")
    p.trials(3, 0, 8)
    for n in range(1, 9):
        p.trials(3, n, 8)
    p.line("generation 3 (of 0-9): best 1.000 m")
    lines = log.getvalue().splitlines()
    assert lines[0] == "evolve run: header" and lines[-1].startswith("generation 3 (of 0-9)")
    assert [ln.split(",")[0] for ln in lines[1:-1]] == ["  generation 3: 2/8 trials done", "  generation 3: 4/8 trials done",
                                                        "  generation 3: 6/8 trials done"]
    assert " s left in this generation" in lines[1] and "\r" not in log.getvalue()


def test_a_terminal_gets_a_bar_that_a_line_replaces():
    tty = Terminal()
    p = ConsoleProgress(tty)
    assert p.bar is True
    p.trials(0, 0, 4)
    p.trials(0, 2, 4)
    assert tty.getvalue().endswith("  generation 0 [" + "#" * 12 + "-" * 12 + "] 2/4 trials, " +
                                   tty.getvalue().rsplit(", ", 1)[1])
    p.line("generation 0 (of 0-4): best 1.000 m")
    assert tty.getvalue().endswith("\r\033[Kgeneration 0 (of 0-4): best 1.000 m\n")


def test_time_left_reads_in_seconds_then_minutes():
    from tailwalker.evolve.progress import minutes

    assert (minutes(12.4), minutes(150.0), minutes(float("nan"))) == (
        "about 12 s left", "about 2.5 min left", "time left not known yet")
