arm:
  backend: can
  axes:
    - {node: 1, eds: drive.eds}
