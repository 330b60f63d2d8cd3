parts:
	- name: a
