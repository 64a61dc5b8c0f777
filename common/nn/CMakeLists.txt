# common/nn: its static library surveyor_nn is defined here once the folder has sources.
