# common/planning: its static library surveyor_planning is defined here once the folder has sources.
