# program tests (case files, bad-input corpus, stages, CLI)
