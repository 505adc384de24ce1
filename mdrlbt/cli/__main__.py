"""``python -m mdrlbt.cli``: the same as the ``mdrlbt`` console script."""

from mdrlbt.cli.program import main

if __name__ == "__main__":
    main()
