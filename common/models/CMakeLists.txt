# common/models: its static library surveyor_models is defined here once the folder has sources.
