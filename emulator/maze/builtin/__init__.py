"""Built-in mazes shipped with the package (text format), loaded by name via load_maze()."""
