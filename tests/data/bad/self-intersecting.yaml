name: bowtie
outline_mm: [[0, 0], [50, 50], [50, 0], [0, 50]]
com_mm: [25, 10]
