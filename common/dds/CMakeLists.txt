# common/dds: its static library surveyor_dds is defined here once the folder has sources.
