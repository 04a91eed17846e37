"""geodetics.app: everything that draws or serves (viser viewer, command line)."""
