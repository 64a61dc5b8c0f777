# common/sim: its static library surveyor_sim is defined here once the folder has sources.
