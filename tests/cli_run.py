"""Running the CLI in this process, for the tests of its output and exit statuses."""
from rotor_opt.cli import main


def in_process(capsys, *args):
    """main() in this process: (exit status, stdout, stderr); argparse's own errors exit."""
    try:
        status = main([str(a) for a in args])
    except SystemExit as stop:
        status = stop.code
    out, err = capsys.readouterr()
    return status, out, err
