from . import interrupt

interrupt.install()  # before the command line's imports: a Ctrl-C from here on ends the run as olpsim says

from .cli import console  # noqa: E402

console()  # ends the process (olpsim/cli/_exit.py)
