"""Storage below everything else: atomic writes and `.npz` archives (no colornav imports)."""
