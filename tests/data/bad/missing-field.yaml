name: plate
com_mm: [25, 20]
