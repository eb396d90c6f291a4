dimension: 2
gains:
	a: 0.2
