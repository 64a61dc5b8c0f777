# common/wire: its static library surveyor_wire is defined here once the folder has sources.
