# The outline closed by repeating vertex 0 as vertex 4 (a repeated vertex: docs/parts.md).
name: closed-plate
outline_mm: [[0, 0], [80, 0], [80, 60], [0, 60], [0, 0]]
com_mm: [30, 20]
