"""``python -m npmdm_cli``: the ``npmdm`` command, as the console script and
``python -m npmdm_cli.cli`` run it."""

from npmdm_cli.cli import main

if __name__ == "__main__":
    main()
