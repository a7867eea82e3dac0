# io tests (ParaView read-back, checkpoints, import)
