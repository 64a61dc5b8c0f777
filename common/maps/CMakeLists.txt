# common/maps: its static library surveyor_maps is defined here once the folder has sources.
