# A fresh task module trained on the HCL virtual robot (paper 2.3): identity robot modules.
# Every limb of the task gets the virtual robot named here, whatever `robot` says.
name: hcl
robot: hcl
